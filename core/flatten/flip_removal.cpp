#include "core/flatten/flip_removal.h"

#include "core/flatten/foldover_untangling.h"

namespace flatcut::flattening {

bool untangle_in_place(PieceLayout& layout, std::span<const std::array<Vec2, 3>> rest) {
  const std::size_t n = layout.vertex_count();
  const auto& faces = layout.faces();
  std::vector<std::vector<std::uint32_t>> neighbours(n);
  for (const auto& face : faces) {
    for (std::size_t k = 0; k < 3; ++k) neighbours[face[k]].push_back(face[(k + 1) % 3]), neighbours[face[(k + 1) % 3]].push_back(face[k]);
  }
  std::vector<std::uint32_t> front;
  std::vector<bool> is_free(n, false);
  std::size_t free_count = 0;
  for (const auto& face : faces) {
    if (layout.signed_area(layout.uv, face) > 0.0) continue;
    for (std::uint32_t v : face) {
      if (!is_free[v]) is_free[v] = true, front.push_back(v), ++free_count;
    }
  }
  const std::vector<Vec2> start = layout.uv;
  bool untangled = false;
  for (int rings = 1, grown = 0; !untangled; rings *= 2) {
    for (; grown < rings && !front.empty(); ++grown) {
      std::vector<std::uint32_t> next;
      for (std::uint32_t v : front) {
        for (std::uint32_t w : neighbours[v]) {
          if (!is_free[w]) is_free[w] = true, next.push_back(w), ++free_count;
        }
      }
      front.swap(next);
    }
    // Past half the piece a local untangling saves little over re-embedding the whole piece.
    if (2 * free_count > n) break;
    layout.uv = start;
    untangled = untangle_foldovers(faces, rest, is_free, layout.uv).untangled;
    if (front.empty()) break;  // the whole piece was free
  }
  if (!untangled) layout.uv = start;
  return untangled;
}

}  // namespace flatcut::flattening
