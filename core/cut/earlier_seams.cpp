#include "core/cut/earlier_seams.h"

#include <algorithm>
#include <string>

#include "core/errors.h"

namespace flatcut {
namespace {

using Triangle = std::array<std::uint64_t, 3>;

Triangle sorted(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

std::string text(const Triangle& t) {
  return "(" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " + std::to_string(t[2]) + ")";
}

}  // namespace

std::vector<PlacedSeam> place_earlier_seams(const SurfaceMesh& mesh, const MeshGraph& graph, const EarlierSeams& earlier,
                                            std::size_t input_vertices) {
  std::vector<Triangle> before;
  before.reserve(earlier.triangles.size());
  for (const Triangle& t : earlier.triangles) before.push_back(sorted(t));
  std::sort(before.begin(), before.end());
  std::vector<std::pair<Triangle, std::uint32_t>> now;  // with its mesh face, to name it
  now.reserve(graph.face_count());
  for (std::uint32_t f = 0; f < graph.face_count(); ++f) {
    const auto& c = graph.faces[f];
    now.push_back({sorted({mesh.source_vertex[c[0]], mesh.source_vertex[c[1]], mesh.source_vertex[c[2]]}), f});
  }
  std::sort(now.begin(), now.end());
  if (now.size() != before.size()) {
    throw Error(ErrorCode::invalid_parameter, "seams_result: the mesh's connectivity differs from the earlier result's: it has " +
                                                  std::to_string(now.size()) + " triangles where the earlier result has " +
                                                  std::to_string(before.size()), {.parameter = "seams_result"});
  }
  for (std::size_t k = 0; k < now.size(); ++k) {
    if (now[k].first == before[k]) continue;
    throw Error(ErrorCode::invalid_parameter, "seams_result: the mesh's connectivity differs from the earlier result's: its triangle " +
                                                  text(now[k].first) + " (of input face " + std::to_string(mesh.source_face[now[k].second]) +
                                                  ") is not in the earlier result, which has " + text(before[k]) + " in its place", {.parameter = "seams_result"});
  }
  return place_given_seams(mesh, graph, earlier.paths, input_vertices);
}

}  // namespace flatcut
