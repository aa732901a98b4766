#include "core/cut/forbidden_region.h"

#include <algorithm>
#include <string>

#include "core/errors.h"
#include "core/mesh/vector_math.h"

namespace flatcut {
namespace {

std::string range_text(const IdRange& range) {
  return range.first == range.last ? std::to_string(range.first) : std::to_string(range.first) + "-" + std::to_string(range.last);
}

void check_range(const IdRange& range, std::size_t count, const char* what, const char* whats) {
  if (range.last < count) return;
  const std::uint64_t missing = std::max<std::uint64_t>(range.first, count);
  throw Error(ErrorCode::invalid_parameter, std::string("forbidden: ") + whats + " " + range_text(range) + ": " + what + " " +
                                                std::to_string(missing) + " does not exist (the mesh has " + std::to_string(count) + " " +
                                                whats + (count == 0 ? "" : ", 0 to " + std::to_string(count - 1)) + ")", {.parameter = "forbidden"});
}

bool in_any(std::span<const IdRange> ranges, std::uint64_t id) {
  for (const IdRange& range : ranges) {
    if (id >= range.first && id <= range.last) return true;
  }
  return false;
}

}  // namespace

std::vector<bool> forbidden_vertices(const SurfaceMesh& mesh, const MeshGraph& graph, const ForbiddenRegion& region,
                                     std::size_t input_vertices, std::size_t input_faces) {
  std::vector<bool> forbidden(graph.vertex_count(), false);
  if (region.empty()) return forbidden;
  for (const IdRange& range : region.faces) check_range(range, input_faces, "face", "faces");
  for (const IdRange& range : region.vertices) check_range(range, input_vertices, "vertex", "vertices");
  if (!region.faces.empty()) {
    for (std::uint32_t f = 0; f < graph.face_count(); ++f) {
      if (!in_any(region.faces, mesh.source_face[f])) continue;
      for (std::uint32_t v : graph.faces[f]) forbidden[v] = true;
    }
  }
  if (!region.vertices.empty()) {
    for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
      if (in_any(region.vertices, mesh.source_vertex[v])) forbidden[v] = true;
    }
  }
  for (std::size_t b = 0; b < region.balls.size(); ++b) {
    const ForbiddenBall& ball = region.balls[b];
    const double squared_radius = ball.radius * ball.radius;
    bool holds_any = false;
    for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
      if (squared_distance(graph.positions[v], ball.centre) > squared_radius) continue;
      forbidden[v] = true;
      holds_any = true;
    }
    if (!holds_any) {
      throw Error(ErrorCode::invalid_parameter, "forbidden: ball " + std::to_string(b) + ": no vertex of the mesh is within its radius " +
                                                    std::to_string(ball.radius) + " of its centre (" + std::to_string(ball.centre[0]) +
                                                    ", " + std::to_string(ball.centre[1]) + ", " + std::to_string(ball.centre[2]) + ")", {.parameter = "forbidden"});
    }
  }
  return forbidden;
}

}  // namespace flatcut
