// The intake's collapse of zero-area faces (repair mode): instead of dropping a zero-area face, which
// leaves a hole of zero area whose rims are boundary edges (a quantised scan loses a fifth of its
// connectivity so, and falls apart into thousands of pieces), the face is taken out of the surface:
//  - a needle (its shortest edge at most a hundredth of its longest) loses its short edge: the edge's
//    two vertices become one (an edge collapse), which removes every face on that edge;
//  - a cap (a corner on its longest edge) gives that corner to the face across the longest edge,
//    which is split in two there, and the cap is removed.
// Both keep the surface closed where it was closed. An edge is collapsed only when its ends share no
// neighbour but the far corners of its faces (the link condition, which keeps the surface manifold)
// and not when both ends are on the boundary with the edge inside (that would pinch). A round does
// independent repairs only (no two touch one vertex), and rounds run until none is left to do; what
// cannot be collapsed is dropped after, as before.
#include <algorithm>
#include <cmath>
#include <string>

#include "core/mesh/intake_steps.h"
#include "core/mesh/vector_math.h"

namespace flatcut::intake_steps {

namespace {

constexpr int max_collapse_rounds = 32;

}  // namespace

void Intake::collapse_zero_area_faces() {
  if (options_.mode != IntakeMode::repair) return;
  const std::size_t vertex_count = soup_.vertex_count();
  auto at = [&](std::uint32_t v) -> const Vec3& { return position(v); };
  auto edge_length_squared = [&](std::uint32_t a, std::uint32_t b) {
    const Vec3 d = minus(at(a), at(b));
    return dot(d, d);
  };

  if (std::none_of(triangles_.begin(), triangles_.end(), [&](const Triangle& t) { return is_degenerate(t); })) return;
  Elements collapsed;
  // The zero-area faces collapsed are the input's zero-area-face defects still: drop_degenerate_triangles
  // reports them with the ones it drops.
  auto note_zero_area = [&](std::uint32_t t) {
    const std::uint32_t source = triangle_source_[t];
    if (zero_area_collapsed_.count++ == 0) zero_area_collapsed_.detail = face_name(source) + " has zero area";
    zero_area_collapsed_.elements.faces.push_back(source);
  };
  std::vector<std::uint8_t> removed;
  std::vector<std::uint8_t> touched(vertex_count, 0);
  std::vector<std::uint32_t> touched_list;
  std::vector<std::uint32_t> neighbours_a, neighbours_b, far_corners;
  for (int round = 0; round < max_collapse_rounds; ++round) {
    const EdgeTable edges = build_edge_table(triangles_, vertex_count);
    std::vector<std::uint8_t> on_boundary(vertex_count, 0);
    for (std::uint32_t e = 0; e + 1 < edges.offsets.size(); ++e) {
      if (edges.face_count(e) == 1) on_boundary[edges.ends[e][0]] = on_boundary[edges.ends[e][1]] = 1;
    }
    // Faces around each vertex, for the link condition.
    const CornersByVertex around = group_corners_by_vertex(triangles_, vertex_count);
    auto neighbours = [&](std::uint32_t v, std::vector<std::uint32_t>& out) {
      out.clear();
      for (std::uint32_t k = around.start[v]; k < around.start[v + 1]; ++k) {
        for (std::uint32_t w : triangles_[around.face(k)]) {
          if (w != v) out.push_back(w);
        }
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    };
    // A round works on the faces as they were at its start, so a repair may only read faces no earlier
    // repair of the round changed. Every changed face has all its corners touched (a collapse touches
    // the whole one-ring of its edge, whose faces it renames; a split touches its four corners), and
    // a repair reads only the faces around its own corners: it may go ahead if those are untouched.
    auto touch = [&](std::uint32_t v) {
      if (!touched[v]) touched_list.push_back(v);
      touched[v] = 1;
    };
    auto touch_around = [&](std::uint32_t v) {
      for (std::uint32_t k = around.start[v]; k < around.start[v + 1]; ++k) {
        for (std::uint32_t w : triangles_[around.face(k)]) touch(w);
      }
    };
    removed.assign(triangles_.size(), 0);
    std::vector<std::uint32_t> rename(vertex_count);
    for (std::uint32_t v = 0; v < vertex_count; ++v) rename[v] = v;
    std::vector<Triangle> added;
    std::vector<std::uint32_t> added_source;
    std::size_t repairs = 0, left = 0;
    for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
      const Triangle& tri = triangles_[t];
      if (!is_degenerate(tri) || removed[t]) continue;
      ++left;
      // Its edges by length: k is the edge from corner k to corner k+1.
      std::array<double, 3> length;
      for (std::uint32_t k = 0; k < 3; ++k) length[k] = edge_length_squared(tri[k], tri[(k + 1) % 3]);
      const auto shortest = static_cast<std::uint32_t>(std::min_element(length.begin(), length.end()) - length.begin());
      const auto longest = static_cast<std::uint32_t>(std::max_element(length.begin(), length.end()) - length.begin());
      if (length[shortest] <= 1e-4 * length[longest]) {
        // Needle: collapse the short edge a-b into a (the lower number).
        std::uint32_t a = tri[shortest], b = tri[(shortest + 1) % 3];
        if (a > b) std::swap(a, b);
        if (a == b || touched[a] || touched[b]) continue;
        const std::uint32_t e = edges.halfedge_edge[3 * t + shortest];
        if (edges.face_count(e) > 2) continue;
        if (on_boundary[a] && on_boundary[b] && edges.face_count(e) == 2) continue;
        neighbours(a, neighbours_a);
        neighbours(b, neighbours_b);
        std::vector<std::uint32_t> common;
        std::set_intersection(neighbours_a.begin(), neighbours_a.end(), neighbours_b.begin(), neighbours_b.end(),
                              std::back_inserter(common));
        far_corners.clear();
        for (std::uint32_t i = edges.offsets[e]; i < edges.offsets[e + 1]; ++i) {
          far_corners.push_back(opposite_corner(edges.halfedges[i]));
        }
        std::sort(far_corners.begin(), far_corners.end());
        if (common != far_corners) continue;  // the link condition
        touch_around(a);
        touch_around(b);
        rename[b] = a;
        for (std::uint32_t i = edges.offsets[e]; i < edges.offsets[e + 1]; ++i) {
          const std::uint32_t face = edges.halfedges[i] / 3;
          if (is_degenerate(triangles_[face])) note_zero_area(face);
          removed[face] = 1;
          collapsed.faces.push_back(triangle_source_[face]);
        }
        ++repairs;
        continue;
      }
      // Cap: corner c lies on the longest edge a-b; the face across a-b takes c.
      const std::uint32_t a = tri[longest], b = tri[(longest + 1) % 3], c = tri[(longest + 2) % 3];
      if (touched[a] || touched[b] || touched[c]) continue;
      const std::uint32_t e = edges.halfedge_edge[3 * t + longest];
      if (edges.face_count(e) > 2) continue;
      std::uint32_t across = no_index;
      for (std::uint32_t i = edges.offsets[e]; i < edges.offsets[e + 1]; ++i) {
        if (edges.halfedges[i] / 3 != t) across = edges.halfedges[i];
      }
      if (across != no_index) {
        const std::uint32_t face = across / 3;
        if (removed[face]) continue;
        // The face across runs b -> a (or a -> b if the file's orientations disagree there); d is its
        // far corner. Its halves b-c-d and c-a-d keep its direction along the edge.
        const std::uint32_t from = halfedge_from(triangles_, across), to = halfedge_to(triangles_, across);
        const std::uint32_t d = opposite_corner(across);
        if (d == c || touched[d]) continue;  // d == c: the two faces are one fold, left to drop_duplicate_triangles
        touch(d);
        removed[face] = 1;
        added.push_back({from, c, d});
        added.push_back({c, to, d});
        added_source.push_back(triangle_source_[face]);
        added_source.push_back(triangle_source_[face]);
      }
      touch(a);
      touch(b);
      touch(c);
      note_zero_area(t);
      removed[t] = 1;
      collapsed.faces.push_back(triangle_source_[t]);
      ++repairs;
    }
    for (std::uint32_t v : touched_list) touched[v] = 0;
    touched_list.clear();
    if (repairs == 0) break;
    std::size_t kept = 0;
    for (std::size_t t = 0; t < triangles_.size(); ++t) {
      if (removed[t]) continue;
      Triangle tri = triangles_[t];
      for (std::uint32_t& v : tri) v = rename[v];
      triangles_[kept] = tri;
      triangle_source_[kept] = triangle_source_[t];
      ++kept;
    }
    triangles_.resize(kept);
    triangle_source_.resize(kept);
    triangles_.insert(triangles_.end(), added.begin(), added.end());
    triangle_source_.insert(triangle_source_.end(), added_source.begin(), added_source.end());
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
      if (rename[v] != v) weld_[v] = rename[v];
    }
    if (repairs == left) break;
  }
  // weld_ must name each vertex's final vertex: follow chains of collapses.
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    std::uint32_t target = weld_[v];
    while (weld_[target] != target) target = weld_[target];
    weld_[v] = target;
  }
  std::sort(collapsed.faces.begin(), collapsed.faces.end());
  collapsed.faces.erase(std::unique(collapsed.faces.begin(), collapsed.faces.end()), collapsed.faces.end());
  const auto count = collapsed.faces.size();
  add_repair(RepairKind::collapsed_zero_area, std::move(collapsed), count,
             std::to_string(count) + " zero-area faces collapsed (a needle's short edge merged, a cap's corner put "
             "into the face across its long edge), leaving no hole");
}

}  // namespace flatcut::intake_steps
