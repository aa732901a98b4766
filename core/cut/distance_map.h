// Boundary geodesic distance maps (paper section 3.1, Definition 1.1): for every vertex, the distance
// along mesh edges to the nearest seed vertex (the boundary, one boundary loop, a growing cut...).
//
//  - basic:    Algorithm MapGeneration. Advances the event list one edge-hop per round; exact only when
//              all edges have one length (the paper's Fig. 2 shows the error otherwise).
//  - adaptive: Algorithm AdaptiveMapGeneration, the paper's default. A vertex joins the event list only
//              once its weight is below a threshold that grows by the shortest edge length per round.
//              Because every edge is at least that long, this is exact shortest-path distance along
//              edges (a Dial-style bucket search), in O(T·E) with T = l_max / l_min.
//  - exact:    multi-source Dijkstra, the reference both paper maps are measured against.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/mesh/mesh_graph.h"

namespace flatcut {

enum class DistanceMapMethod { basic, adaptive, exact };

const char* to_string(DistanceMapMethod method);
std::optional<DistanceMapMethod> parse_distance_map_method(std::string_view name);

// A distance map that can take more seeds: a new cut only lowers distances, so add_seeds() re-examines
// only the vertices it lowers (adaptive, exact) and gives what a full computation from all seeds gives.
// The basic map's rounds depend on the whole seed set, so for it add_seeds() recomputes in full.
//
// Vertices marked in `blocked` (per vertex; empty: none) are neither seeds nor passed through: they keep
// +infinity, and so does every vertex that only they join to a seed. A path that descends the map
// (seam_path.h) therefore goes round them: the forbidden regions of cut_graph.h.
class DistanceMap {
 public:
  DistanceMap(const MeshGraph& graph, DistanceMapMethod method, std::vector<bool> blocked = {});

  // Computes the map from scratch. Vertices no seed can reach (another piece) get +infinity.
  void reset(std::span<const std::uint32_t> seeds);
  // Makes `seeds` seeds too and updates the map.
  void add_seeds(std::span<const std::uint32_t> seeds);

  double operator[](std::uint32_t v) const { return weight_[v]; }
  const std::vector<double>& values() const { return weight_; }
  bool is_seed(std::uint32_t v) const { return seed_[v]; }
  const std::vector<bool>& seed_flags() const { return seed_; }
  DistanceMapMethod method() const { return method_; }
  bool is_blocked(std::uint32_t v) const { return !blocked_.empty() && blocked_[v]; }
  // Vertices whose value the last reset() or add_seeds() examined (its work, for tests and benchmarks).
  std::size_t vertices_touched() const { return touched_; }

 private:
  void compute_basic();
  void compute_adaptive();
  void lower_from(std::span<const std::uint32_t> sources);

  const MeshGraph& graph_;
  DistanceMapMethod method_;
  double shortest_edge_ = 0.0;
  std::vector<double> weight_;
  std::vector<bool> seed_;
  std::vector<bool> blocked_;
  std::vector<std::uint32_t> seed_list_;
  std::size_t touched_ = 0;
};

// One-call form: the map of `method` from `seeds`.
std::vector<double> distance_map(const MeshGraph& graph, std::span<const std::uint32_t> seeds,
                                 DistanceMapMethod method);

}  // namespace flatcut
