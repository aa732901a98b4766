#include "core/cut/given_seams.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "core/errors.h"
#include "core/mesh/vector_math.h"
#include "core/mesh/vertex_grid.h"

namespace flatcut {
namespace {

constexpr std::size_t gap_search_budget_per_vertex = 64;

std::string where(std::size_t path, std::size_t point) {
  return "seams: path " + std::to_string(path) + ", point " + std::to_string(point) + ": ";
}

// The shortest edge path from `from` to the nearest of `targets` (Dijkstra by 3D edge length), from
// `from` to the target reached; empty if none is reachable. Each vertex taken off the heap spends one
// of `budget`; none left: nullopt.
std::optional<std::vector<std::uint32_t>> shortest_path(const MeshGraph& graph, std::uint32_t from, std::span<const std::uint32_t> targets,
                                                        std::vector<double>& distance, std::vector<std::uint32_t>& previous,
                                                        std::size_t& budget) {
  std::vector<std::uint32_t> touched{from};
  distance[from] = 0.0;
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  heap.emplace(0.0, from);
  std::uint32_t reached = UINT32_MAX;
  bool spent = false;
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > distance[v]) continue;
    if (budget == 0) {
      spent = true;
      break;
    }
    --budget;
    if (std::find(targets.begin(), targets.end(), v) != targets.end()) {
      reached = v;
      break;
    }
    const auto neighbours = graph.neighbours(v);
    const auto edges = graph.neighbour_edges(v);
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const std::uint32_t w = neighbours[i];
      const double through = d + graph.edge_length[edges[i]];
      if (through < distance[w]) {
        if (distance[w] == std::numeric_limits<double>::infinity()) touched.push_back(w);
        distance[w] = through;
        previous[w] = v;
        heap.emplace(through, w);
      }
    }
  }
  std::vector<std::uint32_t> path;
  for (std::uint32_t v = reached; v != UINT32_MAX; v = v == from ? UINT32_MAX : previous[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  for (std::uint32_t v : touched) {  // left as found, for the next search
    distance[v] = std::numeric_limits<double>::infinity();
    previous[v] = UINT32_MAX;
  }
  if (spent) return std::nullopt;
  return path;
}

}  // namespace

std::vector<PlacedSeam> place_given_seams(const SurfaceMesh& mesh, const MeshGraph& graph, std::span<const GivenSeam> seams,
                                          std::size_t input_vertices) {
  if (seams.empty()) return {};
  // The mesh's copies of each input vertex: one, several where the intake split it, none where it
  // dropped it or welded it into another (which the id of that other names).
  std::vector<std::uint32_t> copy_offset(input_vertices + 1, 0);
  for (std::uint32_t source : mesh.source_vertex) ++copy_offset[source + 1];
  for (std::size_t u = 0; u < input_vertices; ++u) copy_offset[u + 1] += copy_offset[u];
  std::vector<std::uint32_t> copies(mesh.source_vertex.size());
  {
    std::vector<std::uint32_t> next(copy_offset.begin(), copy_offset.end() - 1);
    for (std::uint32_t v = 0; v < mesh.source_vertex.size(); ++v) copies[next[mesh.source_vertex[v]]++] = v;
  }
  const double longest_edge = graph.edge_length.empty() ? 0.0 : *std::max_element(graph.edge_length.begin(), graph.edge_length.end());
  std::optional<VertexGrid> grid;  // made for the first 3D point
  // The gaps' searches together may take vertices off their heaps this many times: a seam of many far
  // apart points on a large mesh is refused rather than searched for minutes.
  std::size_t search_budget = gap_search_budget_per_vertex * graph.vertex_count();

  const auto candidates_of = [&](std::size_t path, std::size_t point, const GivenSeamPoint& given) -> std::vector<std::uint32_t> {
    if (given.vertex) {
      const std::uint64_t u = *given.vertex;
      if (u >= input_vertices) {
        throw Error(ErrorCode::invalid_parameter, where(path, point) + "vertex " + std::to_string(u) + " does not exist (the mesh has " +
                                                      std::to_string(input_vertices) + " vertices, 0 to " +
                                                      std::to_string(input_vertices - 1) + ")", {.parameter = "seams"});
      }
      if (copy_offset[u] == copy_offset[u + 1]) {
        throw Error(ErrorCode::invalid_parameter, where(path, point) + "vertex " + std::to_string(u) +
                                                      " is on no face the intake kept (unused, or welded into another vertex)", {.parameter = "seams"});
      }
      return {copies.begin() + copy_offset[u], copies.begin() + copy_offset[u + 1]};
    }
    for (double c : given.point) {
      if (!std::isfinite(c)) throw Error(ErrorCode::invalid_parameter, where(path, point) + "a coordinate is not finite", {.parameter = "seams"});
    }
    if (!grid) grid.emplace(graph, longest_edge);
    const std::optional<std::uint32_t> nearest = grid->nearest(given.point, grid->cell());
    if (!nearest) {
      throw Error(ErrorCode::invalid_parameter, where(path, point) + "the point is not on the mesh: no vertex is within the longest edge (" +
                                                    std::to_string(longest_edge) + ") of it", {.parameter = "seams"});
    }
    return {*nearest};
  };

  std::vector<double> distance(graph.vertex_count(), std::numeric_limits<double>::infinity());
  std::vector<std::uint32_t> previous(graph.vertex_count(), UINT32_MAX);
  std::vector<PlacedSeam> placed;
  for (std::size_t k = 0; k < seams.size(); ++k) {
    const GivenSeam& seam = seams[k];
    if (seam.size() < 2) throw Error(ErrorCode::invalid_parameter, where(k, 0) + "a seam needs two points at least", {.parameter = "seams"});
    PlacedSeam path;
    // The first point's copy: the one with a neighbour among the second point's copies, else the first.
    const std::vector<std::uint32_t> first = candidates_of(k, 0, seam[0]);
    std::vector<std::uint32_t> next = candidates_of(k, 1, seam[1]);
    std::uint32_t at = first[0];
    for (std::uint32_t a : first) {
      if (std::any_of(next.begin(), next.end(), [&](std::uint32_t b) { return graph.edge_between(a, b) != no_edge; })) {
        at = a;
        break;
      }
    }
    path.vertices.push_back(at);
    for (std::size_t i = 1; i < seam.size(); ++i) {
      if (i > 1) next = candidates_of(k, i, seam[i]);
      if (std::find(next.begin(), next.end(), at) != next.end()) continue;  // the same vertex again (two points snapped together)
      const auto step = std::find_if(next.begin(), next.end(), [&](std::uint32_t b) { return graph.edge_between(at, b) != no_edge; });
      if (step != next.end()) {
        at = *step;
        path.vertices.push_back(at);
        continue;
      }
      const std::optional<std::vector<std::uint32_t>> found = shortest_path(graph, at, next, distance, previous, search_budget);
      if (!found) {
        throw Error(ErrorCode::invalid_parameter, where(k, i) + "joining the seams' points that are not neighbours took more "
                                                  "searching than " + std::to_string(gap_search_budget_per_vertex) +
                                                  " times the mesh's vertices: give the seams by more, closer points", {.parameter = "seams"});
      }
      const std::vector<std::uint32_t>& joined = *found;
      if (joined.empty()) {
        throw Error(ErrorCode::invalid_parameter, where(k, i) + "the point is on another piece of the mesh than the point before it", {.parameter = "seams"});
      }
      path.vertices.insert(path.vertices.end(), joined.begin() + 1, joined.end());
      at = joined.back();
      ++path.joined_gaps;
    }
    if (path.vertices.size() < 2) throw Error(ErrorCode::invalid_parameter, where(k, 0) + "every point of the seam is the same vertex", {.parameter = "seams"});
    placed.push_back(std::move(path));
  }
  return placed;
}

}  // namespace flatcut
