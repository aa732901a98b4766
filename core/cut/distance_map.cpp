#include "core/cut/distance_map.h"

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

DistanceMap::DistanceMap(const MeshGraph& graph, DistanceMapMethod method, std::vector<bool> blocked)
    : graph_(graph),
      method_(method),
      weight_(graph.vertex_count(), infinity),
      seed_(graph.vertex_count(), false),
      blocked_(std::move(blocked)) {
  shortest_edge_ = graph.edge_length.empty() ? 1.0 : *std::min_element(graph.edge_length.begin(), graph.edge_length.end());
}

void DistanceMap::reset(std::span<const std::uint32_t> seeds) {
  std::fill(weight_.begin(), weight_.end(), infinity);
  std::fill(seed_.begin(), seed_.end(), false);
  seed_list_.clear();
  for (std::uint32_t s : seeds) {
    if (is_blocked(s)) continue;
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
    if (seed_[s] || is_blocked(s)) continue;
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
        if (is_blocked(j)) continue;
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

// Vertices the event list is waiting on: relaxed, not yet passed, each filed under the round whose
// threshold will pass it. A ring of rounds when T = l_max / l_min is moderate (every pending round lies
// within T + 1 of the current one), a heap otherwise.
class WaitingVertices {
 public:
  WaitingVertices(double longest_over_shortest) {
    const double span = std::ceil(longest_over_shortest) + 2.0;
    if (span <= ring_limit) ring_.resize(static_cast<std::size_t>(span));
  }

  void add(std::uint32_t v, std::uint64_t round) {
    if (ring_.empty()) {
      heap_.emplace(round, v);
    } else {
      ring_[round % ring_.size()].push_back(v);
      ++ring_count_;
    }
  }

  // Moves the vertices filed under `round` (and, from the heap, any earlier ones) into `out`.
  void take(std::uint64_t round, std::vector<std::uint32_t>& out) {
    if (ring_.empty()) {
      while (!heap_.empty() && heap_.top().first <= round) {
        out.push_back(heap_.top().second);
        heap_.pop();
      }
      return;
    }
    auto& bucket = ring_[round % ring_.size()];
    ring_count_ -= bucket.size();
    out.insert(out.end(), bucket.begin(), bucket.end());
    bucket.clear();
  }

  // The first round at or after `round` with a vertex filed, if any.
  std::optional<std::uint64_t> next_round(std::uint64_t round) const {
    if (ring_.empty()) return heap_.empty() ? std::nullopt : std::optional(std::max(round, heap_.top().first));
    if (ring_count_ == 0) return std::nullopt;
    for (std::uint64_t r = round;; ++r) {
      if (!ring_[r % ring_.size()].empty()) return r;
    }
  }

 private:
  static constexpr double ring_limit = 1 << 16;
  std::vector<std::vector<std::uint32_t>> ring_;
  std::size_t ring_count_ = 0;
  std::priority_queue<std::pair<std::uint64_t, std::uint32_t>, std::vector<std::pair<std::uint64_t, std::uint32_t>>,
                      std::greater<>>
      heap_;
};

// Algorithm AdaptiveMapGeneration (paper section 3.1). The printed loop ends "while (L_v = phi)", an OCR
// slip for "while (L_v != phi)": the text says the list moves until it has crossed the whole surface.
// Line 14's test is read as applying to every neighbour, relaxed or not, so that a vertex left behind
// because its weight was still over the threshold lambda is passed in a later round; line 18 keeps its
// neighbour in the list for exactly that.
//
// Kept in the list, a vertex of final weight relaxes nothing new: in each later round it only re-tests
// its waiting neighbours against the raised threshold. Here the waiting vertices are filed under the
// round whose threshold passes them (round r has lambda = r * l_min, and a vertex passes in the first
// round with weight < lambda) instead of being re-tested every round, and rounds with nothing to do
// are skipped. Each round therefore passes the same vertices with the same weights as the paper's loop,
// but a needle-short edge (a tiny l_min) costs no empty rounds and a long wait costs no rescans.
void DistanceMap::compute_adaptive() {
  const double step = shortest_edge_;
  const double longest = graph_.edge_length.empty() ? step : *std::max_element(graph_.edge_length.begin(), graph_.edge_length.end());
  WaitingVertices waiting(longest / step);
  std::vector<bool> passed(seed_);
  std::vector<std::uint32_t> fresh = seed_list_, next, due;
  auto round_passing = [step](double weight) { return static_cast<std::uint64_t>(std::floor(weight / step)) + 1; };
  std::uint64_t round = 1;
  touched_ = fresh.size();
  while (true) {
    const double lambda = static_cast<double>(round) * step;
    // Lines 11-16: the newly passed vertices relax their neighbours.
    for (std::uint32_t k : fresh) {
      const auto neighbours = graph_.neighbours(k);
      const auto edges = graph_.neighbour_edges(k);
      for (std::size_t i = 0; i < neighbours.size(); ++i) {
        const std::uint32_t j = neighbours[i];
        if (is_blocked(j)) continue;
        if (passed[j]) {
          weight_[j] = std::min(weight_[j], weight_[k] + graph_.edge_length[edges[i]]);
          continue;
        }
        const double through_k = weight_[k] + graph_.edge_length[edges[i]];
        if (through_k < weight_[j]) {
          weight_[j] = through_k;
          waiting.add(j, std::max(round, round_passing(through_k)));
        }
      }
    }
    // Lines 14 and 17-18: every waiting vertex whose weight is now under lambda is passed.
    due.clear();
    waiting.take(round, due);
    for (std::uint32_t j : due) {
      if (passed[j] || !(weight_[j] < lambda)) continue;  // filed again under a later round, or passed
      passed[j] = true;
      next.push_back(j);
    }
    touched_ += next.size();
    fresh.swap(next);
    next.clear();
    if (fresh.empty()) {
      const auto later = waiting.next_round(round + 1);
      if (!later) break;
      round = *later;
    } else {
      ++round;
    }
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
      if (is_blocked(j)) continue;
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
