#include "core/algorithms/distance_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace flatcut {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

}  // namespace

const char* to_string(DistanceMapMethod method) {
  switch (method) {
    case DistanceMapMethod::basic: return "basic";
    case DistanceMapMethod::adaptive: return "adaptive";
    case DistanceMapMethod::exact: return "exact";
  }
  return "unknown";
}

std::optional<DistanceMapMethod> parse_distance_map_method(std::string_view name) {
  if (name == "basic") return DistanceMapMethod::basic;
  if (name == "adaptive") return DistanceMapMethod::adaptive;
  if (name == "exact") return DistanceMapMethod::exact;
  return std::nullopt;
}

DistanceMap::DistanceMap(const MeshGraph& graph, DistanceMapMethod method)
    : graph_(graph), method_(method), weight_(graph.vertex_count(), infinity), seed_(graph.vertex_count(), false) {
  shortest_edge_ = graph.edge_length.empty() ? 1.0 : *std::min_element(graph.edge_length.begin(), graph.edge_length.end());
}

void DistanceMap::reset(std::span<const std::uint32_t> seeds) {
  std::fill(weight_.begin(), weight_.end(), infinity);
  std::fill(seed_.begin(), seed_.end(), false);
  seed_list_.clear();
  for (std::uint32_t s : seeds) {
    if (!seed_[s]) seed_list_.push_back(s);
    seed_[s] = true;
    weight_[s] = 0.0;
  }
  switch (method_) {
    case DistanceMapMethod::basic: compute_basic(); break;
    case DistanceMapMethod::adaptive: compute_adaptive(); break;
    case DistanceMapMethod::exact: lower_from(seed_list_); break;
  }
}

void DistanceMap::add_seeds(std::span<const std::uint32_t> seeds) {
  std::vector<std::uint32_t> fresh;
  for (std::uint32_t s : seeds) {
    if (seed_[s]) continue;
    seed_[s] = true;
    seed_list_.push_back(s);
    fresh.push_back(s);
  }
  if (method_ == DistanceMapMethod::basic) {
    const std::vector<std::uint32_t> all = seed_list_;
    reset(all);
    return;
  }
  for (std::uint32_t s : fresh) weight_[s] = 0.0;
  lower_from(fresh);
}

// Algorithm MapGeneration (paper section 3.1), line for line: the event list L moves one hop per round;
// every neighbour of L is relaxed, and those not passed before form the next list.
void DistanceMap::compute_basic() {
  std::vector<bool> passed(seed_);
  std::vector<std::uint32_t> list = seed_list_, next;
  touched_ = list.size();
  while (!list.empty()) {
    for (std::uint32_t k : list) {
      const auto neighbours = graph_.neighbours(k);
      const auto edges = graph_.neighbour_edges(k);
      for (std::size_t i = 0; i < neighbours.size(); ++i) {
        const std::uint32_t j = neighbours[i];
        const double through_k = weight_[k] + graph_.edge_length[edges[i]];
        if (through_k < weight_[j]) weight_[j] = through_k;
        if (!passed[j]) {
          passed[j] = true;
          next.push_back(j);
        }
      }
    }
    touched_ += next.size();
    list.swap(next);
    next.clear();
  }
}

// Algorithm AdaptiveMapGeneration (paper section 3.1). The printed loop ends "while (L_v = phi)", an OCR
// slip for "while (L_v != phi)": the text says the list moves until it has crossed the whole surface.
// Line 14's test is read as applying to every neighbour, relaxed or not, so that a vertex left behind
// because its weight was still over the threshold is passed in a later round (line 18 keeps its
// neighbour in the list for exactly that).
//
// A round in which no vertex of the list was newly passed relaxes nothing new: it only raises the
// threshold. Such rounds are skipped in one step, to the first threshold that passes a vertex, so that a
// needle-short edge (a tiny l_min) cannot make the loop run for billions of empty rounds.
void DistanceMap::compute_adaptive() {
  std::vector<bool> passed(seed_);
  std::vector<bool> in_next(graph_.vertex_count(), false);
  std::vector<std::uint32_t> list = seed_list_, next;
  std::vector<bool> fresh(graph_.vertex_count(), false);  // passed in the previous round
  for (std::uint32_t s : list) fresh[s] = true;
  const double step = shortest_edge_;
  double round = 1.0;  // the threshold lambda is round * l_min
  touched_ = list.size();
  while (!list.empty()) {
    const bool any_fresh = std::any_of(list.begin(), list.end(), [&](std::uint32_t k) { return fresh[k]; });
    if (!any_fresh) {
      // Nothing new to relax: jump to the first threshold above the lightest unpassed neighbour.
      double lightest = infinity;
      for (std::uint32_t k : list) {
        for (std::uint32_t j : graph_.neighbours(k)) {
          if (!passed[j]) lightest = std::min(lightest, weight_[j]);
        }
      }
      if (lightest == infinity) break;
      round = std::max(round, std::floor(lightest / step) + 1.0);
    }
    const double lambda = round * step;
    for (std::uint32_t k : list) fresh[k] = false;
    for (std::uint32_t k : list) {
      const auto neighbours = graph_.neighbours(k);
      const auto edges = graph_.neighbour_edges(k);
      for (std::size_t i = 0; i < neighbours.size(); ++i) {
        const std::uint32_t j = neighbours[i];
        const double through_k = weight_[k] + graph_.edge_length[edges[i]];
        if (through_k < weight_[j]) weight_[j] = through_k;
        if (!passed[j] && weight_[j] < lambda) {
          passed[j] = true;
          fresh[j] = true;
          in_next[j] = true;
          next.push_back(j);
          ++touched_;
        }
      }
    }
    for (std::uint32_t k : list) {
      if (in_next[k]) continue;
      for (std::uint32_t j : graph_.neighbours(k)) {
        if (!passed[j]) {
          in_next[k] = true;
          next.push_back(k);
          break;
        }
      }
    }
    for (std::uint32_t k : next) in_next[k] = false;
    list.swap(next);
    next.clear();
    round += 1.0;
  }
}

// Multi-source Dijkstra from `sources` (already at their weights), visiting only vertices it lowers.
void DistanceMap::lower_from(std::span<const std::uint32_t> sources) {
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::uint32_t s : sources) queue.emplace(weight_[s], s);
  touched_ = 0;
  while (!queue.empty()) {
    const auto [weight, k] = queue.top();
    queue.pop();
    if (weight > weight_[k]) continue;
    ++touched_;
    const auto neighbours = graph_.neighbours(k);
    const auto edges = graph_.neighbour_edges(k);
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const std::uint32_t j = neighbours[i];
      const double through_k = weight + graph_.edge_length[edges[i]];
      if (through_k < weight_[j]) {
        weight_[j] = through_k;
        queue.emplace(through_k, j);
      }
    }
  }
}

std::vector<double> distance_map(const MeshGraph& graph, std::span<const std::uint32_t> seeds,
                                 DistanceMapMethod method) {
  DistanceMap map(graph, method);
  map.reset(seeds);
  return map.values();
}

}  // namespace flatcut
