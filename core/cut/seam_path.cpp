#include "core/cut/seam_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <unordered_map>

namespace flatcut {
namespace {

// Exact shortest path along edges from `start` to the nearest seed: Dijkstra from the start, stopped at
// the first seed it settles, through vertices of finite weight only (the others reach no seed, or are
// blocked). Returns the vertices after `start` up to and including that seed.
std::vector<std::uint32_t> shortest_path_to_seeds(const MeshGraph& graph, std::span<const double> weights,
                                                  const std::vector<bool>& is_seed, std::uint32_t start) {
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  std::unordered_map<std::uint32_t, std::pair<double, std::uint32_t>> best;  // vertex -> (distance, previous)
  best[start] = {0.0, start};
  queue.emplace(0.0, start);
  while (!queue.empty()) {
    const auto [distance, v] = queue.top();
    queue.pop();
    if (distance > best[v].first) continue;
    if (is_seed[v]) {
      std::vector<std::uint32_t> path;
      for (std::uint32_t at = v; at != start; at = best[at].second) path.push_back(at);
      std::reverse(path.begin(), path.end());
      return path;
    }
    const auto neighbours = graph.neighbours(v);
    const auto edges = graph.neighbour_edges(v);
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      if (!std::isfinite(weights[neighbours[i]])) continue;
      const double through_v = distance + graph.edge_length[edges[i]];
      auto [it, inserted] = best.try_emplace(neighbours[i], through_v, v);
      if (inserted || through_v < it->second.first) {
        it->second = {through_v, v};
        queue.emplace(through_v, neighbours[i]);
      }
    }
  }
  throw std::logic_error("seam path: no seed reachable from vertex " + std::to_string(start));
}

}  // namespace

SeamPath descend_to_seeds(const MeshGraph& graph, std::span<const double> weights, const std::vector<bool>& is_seed,
                          std::uint32_t start) {
  SeamPath path;
  path.vertices.push_back(start);
  std::uint32_t at = start;
  // The paper loops "while (W_vs != 0)"; seeds are exactly the vertices of weight 0.
  while (!is_seed[at]) {
    const auto neighbours = graph.neighbours(at);
    const auto edges = graph.neighbour_edges(at);
    double steepest = 0.0;
    std::uint32_t next = at;
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const double descent = (weights[at] - weights[neighbours[i]]) / graph.edge_length[edges[i]];
      if (descent > steepest) {
        steepest = descent;
        next = neighbours[i];
      }
    }
    if (next == at) {
      // A plateau or local minimum of an approximate map: no neighbour is lower.
      const auto rest = shortest_path_to_seeds(graph, weights, is_seed, at);
      path.vertices.insert(path.vertices.end(), rest.begin(), rest.end());
      path.used_exact_fallback = true;
      return path;
    }
    path.vertices.push_back(next);
    at = next;
  }
  return path;
}

}  // namespace flatcut
