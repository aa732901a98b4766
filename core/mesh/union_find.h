// Disjoint sets over 0..n-1 with path halving, the larger index joining the smaller: near-constant time
// per operation on mesh-shaped inputs, at one array of memory.
#pragma once

#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace flatcut {

class UnionFind {
 public:
  explicit UnionFind(std::uint32_t count) : parent_(count) {
    std::iota(parent_.begin(), parent_.end(), 0u);
  }

  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }

  // Joins the sets of a and b; false if they were one set already.
  bool unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a > b) std::swap(a, b);
    parent_[b] = a;
    return true;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace flatcut
