#include "core/numerics/nested_dissection.h"

#include <algorithm>
#include <utility>

namespace flatcut {
namespace {

class Dissection {
 public:
  Dissection(const SymmetricPattern& pattern, int leaf_size)
      : leaf_size_(static_cast<std::size_t>(std::max(leaf_size, 1))) {
    const std::size_t n = pattern.column_start.size() - 1;
    // Both directions of every entry below the diagonal, as adjacency lists.
    start_.assign(n + 1, 0);
    for (std::size_t j = 0; j < n; ++j) {
      for (int p = pattern.column_start[j]; p < pattern.column_start[j + 1]; ++p) {
        const auto i = static_cast<std::size_t>(pattern.rows[static_cast<std::size_t>(p)]);
        if (i > j) ++start_[i + 1], ++start_[j + 1];
      }
    }
    for (std::size_t v = 0; v < n; ++v) start_[v + 1] += start_[v];
    neighbour_.resize(static_cast<std::size_t>(start_[n]));
    std::vector<int> next(start_.begin(), start_.end() - 1);
    for (std::size_t j = 0; j < n; ++j) {
      for (int p = pattern.column_start[j]; p < pattern.column_start[j + 1]; ++p) {
        const int i = pattern.rows[static_cast<std::size_t>(p)];
        if (static_cast<std::size_t>(i) <= j) continue;
        neighbour_[static_cast<std::size_t>(next[static_cast<std::size_t>(i)]++)] = static_cast<int>(j);
        neighbour_[static_cast<std::size_t>(next[j]++)] = i;
      }
    }
    part_.assign(n, -1);
    region_.assign(n, 0);
  }

  std::vector<int> run() && {
    std::vector<int> all(part_.size());
    for (std::size_t v = 0; v < all.size(); ++v) all[v] = static_cast<int>(v);
    dissect(std::move(all));
    return std::move(part_);
  }

 private:
  // Gives the vertices of `region` (any set, connected or not) their parts. Each side of a separator
  // holds at most about 70 % of its piece, so the recursion is at most about 2 log2(n) deep.
  void dissect(std::vector<int> region) {
    const int tag = ++last_region_;
    for (int v : region) region_[static_cast<std::size_t>(v)] = tag;
    for (int seed : region) {
      // A search moves the piece it reaches to a region of its own, and each piece is given parts.
      if (region_[static_cast<std::size_t>(seed)] == tag) dissect_component(seed, tag, region.size());
    }
  }

  // The connected piece of region `tag` (of region_size vertices) that holds `seed`.
  void dissect_component(int seed, int tag, std::size_t region_size) {
    std::vector<int> order;  // the piece in breadth-first order
    order.reserve(region_size);
    std::vector<std::size_t> level_end;
    tag = search(seed, tag, order, level_end);
    if (order.size() > leaf_size_) {
      // Restarted from the least connected vertex of the last level, as George and Liu's
      // pseudo-peripheral vertex is found; their further restarts changed the factors here by under 1 %.
      const std::size_t last_begin = level_end.size() > 1 ? level_end[level_end.size() - 2] : 0;
      const auto far = std::min_element(order.begin() + static_cast<std::ptrdiff_t>(last_begin), order.end(),
                                        [&](int a, int b) { return degree(a) < degree(b); });
      std::vector<int> again;
      again.reserve(order.size());
      std::vector<std::size_t> again_end;
      tag = search(*far, tag, again, again_end);
      if (again_end.size() > level_end.size()) order.swap(again), level_end.swap(again_end);
    }
    if (order.size() <= leaf_size_ || level_end.size() < 3) {
      const int part = next_part_++;
      for (int v : order) give_part(v, part);
      return;
    }
    // The smallest level that leaves at least 30 % of the piece on either side, else the median
    // vertex's; never the first or the last: smaller factors than the median level alone gives.
    const double piece = static_cast<double>(order.size());
    auto level_size = [&](std::size_t m) { return level_end[m] - level_end[m - 1]; };
    std::size_t median = 0;
    while (level_end[median] <= order.size() / 2) ++median;
    std::size_t separating = std::clamp<std::size_t>(median, 1, level_end.size() - 2);
    for (std::size_t m = 1; m + 1 < level_end.size(); ++m) {
      const bool balanced = static_cast<double>(level_end[m - 1]) >= 0.3 * piece &&
                            static_cast<double>(order.size() - level_end[m]) >= 0.3 * piece;
      if (balanced && level_size(m) < level_size(separating)) separating = m;
    }
    // The separator level's vertices with no neighbour in the next level separate nothing: they join
    // the side before it.
    const auto begin = order.begin();
    std::vector<int> before(begin, begin + static_cast<std::ptrdiff_t>(level_end[separating - 1]));
    std::vector<int> after(begin + static_cast<std::ptrdiff_t>(level_end[separating]), order.end());
    const int after_tag = ++last_region_;  // marks the next level's vertices (and the later ones)
    for (int w : after) region_[static_cast<std::size_t>(w)] = after_tag;
    std::vector<int> separator;
    for (std::size_t k = level_end[separating - 1]; k < level_end[separating]; ++k) {
      const int v = order[k];
      const auto vi = static_cast<std::size_t>(v);
      bool separates = false;
      for (int p = start_[vi]; p < start_[vi + 1] && !separates; ++p) separates = region_[static_cast<std::size_t>(neighbour_[static_cast<std::size_t>(p)])] == after_tag;
      (separates ? separator : before).push_back(v);
    }
    order = {};
    dissect(std::move(before));
    dissect(std::move(after));
    const int part = next_part_++;
    for (int v : separator) give_part(v, part);
  }

  // Breadth-first search of region `tag` from `from`: `order` lists the piece it reaches level by
  // level, level k ending at level_end[k]. The piece is moved to a new region, whose tag is returned
  // (one array read per edge crossed: the searches are most of the dissection's time).
  int search(int from, int tag, std::vector<int>& order, std::vector<std::size_t>& level_end) {
    const int reached = ++last_region_;
    order.clear();
    order.push_back(from);
    level_end.clear();
    region_[static_cast<std::size_t>(from)] = reached;
    for (std::size_t begin = 0; begin < order.size();) {
      const std::size_t end = order.size();
      for (std::size_t k = begin; k < end; ++k) {
        const auto v = static_cast<std::size_t>(order[k]);
        for (int p = start_[v]; p < start_[v + 1]; ++p) {
          const int w = neighbour_[static_cast<std::size_t>(p)];
          const auto wi = static_cast<std::size_t>(w);
          if (region_[wi] != tag) continue;
          region_[wi] = reached;
          order.push_back(w);
        }
      }
      level_end.push_back(end);
      begin = end;
    }
    return reached;
  }

  int degree(int v) const { return start_[static_cast<std::size_t>(v) + 1] - start_[static_cast<std::size_t>(v)]; }
  void give_part(int v, int part) {
    part_[static_cast<std::size_t>(v)] = part;
    region_[static_cast<std::size_t>(v)] = -1;
  }

  std::size_t leaf_size_;
  std::vector<int> start_, neighbour_;  // adjacency lists
  std::vector<int> part_;    // -1 until given
  std::vector<int> region_;  // the region the vertex last joined, -1 once it has a part
  int last_region_ = 0, next_part_ = 0;
};

}  // namespace

std::vector<int> nested_dissection_parts(const SymmetricPattern& pattern, int leaf_size) {
  if (pattern.column_start.size() <= 1) return {};
  return Dissection(pattern, leaf_size).run();
}

}  // namespace flatcut
