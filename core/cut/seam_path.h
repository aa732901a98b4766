// Algorithm PathGeneration (paper section 3.2): from a vertex, walk to the seeds of a distance map by
// steepest descent, each step to the neighbour with the largest descent f_d(v_i, v_j) = (w_i - w_j) /
// |v_i v_j| (eq. 1). On an exact map the steepest neighbour lies on a shortest path and the walk ends;
// where an approximate map has a plateau or a local minimum (f_d <= 0 everywhere), the rest of the path
// is the exact shortest path to the seeds instead, and the result says so.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cut/distance_map.h"
#include "core/mesh/mesh_graph.h"

namespace flatcut {

struct SeamPath {
  std::vector<std::uint32_t> vertices;  // from the start vertex to the first seed reached
  bool used_exact_fallback = false;     // the descent stalled and Dijkstra finished the path
};

// weights: per vertex, the map's values; is_seed: per vertex, whether it is a seed (weight 0).
// Precondition: `start` has a finite weight (it reaches a seed). The path keeps to vertices of finite
// weight, so it passes no vertex the map was blocked at. A start that is a seed gives [start].
SeamPath descend_to_seeds(const MeshGraph& graph, std::span<const double> weights, const std::vector<bool>& is_seed,
                          std::uint32_t start);

// The same on a DistanceMap.
inline SeamPath descend_to_seeds(const MeshGraph& graph, const DistanceMap& map, std::uint32_t start) {
  return descend_to_seeds(graph, map.values(), map.seed_flags(), start);
}

}  // namespace flatcut
