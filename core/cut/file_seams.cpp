#include "core/cut/file_seams.h"

#include <limits>
#include <string>

#include "core/errors.h"
#include "core/mesh/vector_math.h"

namespace flatcut {
namespace {

// The texture vertex of mesh face f's corner at mesh vertex v: that of its polygon's corner at the same
// user vertex, or else (a vertex the intake welded) at the nearest position.
std::int64_t corner_texture(const PolygonSoup& soup, const SurfaceMesh& mesh, const MeshGraph& graph, std::uint32_t f, std::uint32_t v) {
  const std::size_t p = mesh.source_face[f];
  const std::uint64_t first = soup.polygon_offsets[p], last = soup.polygon_offsets[p + 1];
  std::uint64_t best = first;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::uint64_t c = first; c < last; ++c) {
    const auto u = static_cast<std::size_t>(soup.polygon_vertices[c]);
    if (u == mesh.source_vertex[v]) return soup.corner_textures[c];
    const double d = squared_distance(soup.positions[u], graph.positions[v]);
    if (d < nearest) {
      nearest = d;
      best = c;
    }
  }
  return soup.corner_textures[best];
}

}  // namespace

const char* to_string(SeamsFrom from) {
  switch (from) {
    case SeamsFrom::none: return "none";
    case SeamsFrom::uv: return "uv";
    case SeamsFrom::groups: return "groups";
    case SeamsFrom::result: return "result";
  }
  return "none";
}

std::optional<SeamsFrom> parse_seams_from(std::string_view name) {
  for (SeamsFrom from : {SeamsFrom::none, SeamsFrom::uv, SeamsFrom::groups, SeamsFrom::result}) {
    if (name == to_string(from)) return from;
  }
  return std::nullopt;
}

std::vector<PlacedSeam> file_seams(const PolygonSoup& soup, const SurfaceMesh& mesh, const MeshGraph& graph, SeamsFrom from) {
  if (from == SeamsFrom::none || from == SeamsFrom::result) return {};
  if (from == SeamsFrom::uv && soup.corner_textures.empty()) {
    throw Error(ErrorCode::invalid_parameter, std::string("seams_from uv: the ") + to_string(soup.format) +
                                                  " file gives no texture coordinates (no face corner names a vt)", {.parameter = "seams_from"});
  }
  if (from == SeamsFrom::groups && soup.polygon_groups.empty()) {
    throw Error(ErrorCode::invalid_parameter, std::string("seams_from groups: the ") + to_string(soup.format) +
                                                  " file has no o, g or usemtl statement", {.parameter = "seams_from"});
  }
  if (from == SeamsFrom::uv) {
    for (std::size_t p = 0; p < soup.polygon_count(); ++p) {
      for (std::uint64_t c = soup.polygon_offsets[p]; c < soup.polygon_offsets[p + 1]; ++c) {
        if (soup.corner_textures[c] < static_cast<std::int64_t>(soup.texture_count)) continue;
        throw Error(ErrorCode::invalid_parameter, "seams_from uv: face " + std::to_string(p) +
                                                      (soup.polygon_lines.empty() ? "" : " (line " + std::to_string(soup.polygon_lines[p]) + ")") +
                                                      " names texture vertex " + std::to_string(soup.corner_textures[c] + 1) +
                                                      ", but the file has " + std::to_string(soup.texture_count) + " vt", {.parameter = "seams_from"});
      }
    }
  }
  std::vector<bool> seam(graph.edge_count(), false);
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    if (graph.boundary_edge[e]) continue;
    const auto [f, g] = graph.edge_faces[e];
    if (from == SeamsFrom::groups) {
      seam[e] = soup.polygon_groups[mesh.source_face[f]] != soup.polygon_groups[mesh.source_face[g]];
      continue;
    }
    for (std::uint32_t v : graph.edges[e]) {
      if (corner_texture(soup, mesh, graph, f, v) != corner_texture(soup, mesh, graph, g, v)) seam[e] = true;
    }
  }
  // Chains: from each vertex where the boundaries meet or end (not two seam edges), along vertices with
  // two, to the next such vertex; then what is left, closed loops.
  std::vector<std::uint32_t> degree(graph.vertex_count(), 0);
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    if (seam[e]) ++degree[graph.edges[e][0]], ++degree[graph.edges[e][1]];
  }
  std::vector<bool> walked(graph.edge_count(), false);
  std::vector<PlacedSeam> paths;
  const auto walk = [&](std::uint32_t start, std::uint32_t first_edge) {
    PlacedSeam path;
    path.from_file = true;
    path.vertices.push_back(start);
    for (std::uint32_t at = start, edge = first_edge;;) {
      walked[edge] = true;
      at = graph.edges[edge][0] == at ? graph.edges[edge][1] : graph.edges[edge][0];
      path.vertices.push_back(at);
      if (degree[at] != 2 || at == start) break;
      const auto edges = graph.neighbour_edges(at);
      edge = UINT32_MAX;
      for (std::uint32_t next : edges) {
        if (seam[next] && !walked[next]) edge = next;
      }
      if (edge == UINT32_MAX) break;
    }
    paths.push_back(std::move(path));
  };
  for (int pass = 0; pass < 2; ++pass) {  // junctions and ends first, then the loops
    for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
      if (degree[v] == 0 || (pass == 0 && degree[v] == 2)) continue;
      for (std::uint32_t e : graph.neighbour_edges(v)) {
        if (seam[e] && !walked[e]) walk(v, e);
      }
    }
  }
  return paths;
}

}  // namespace flatcut
