// The intake's welding step: which stored vertices share a position, and which of them become one.
//
// weld=auto and weld=tolerance weld only where welding repairs: a group of coincident vertices is
// merged when every edge the merge joins is two boundary edges becoming one interior edge, and the
// merged vertex is left with a single fan of faces, no face with two corners in the group and no face
// repeating another's vertices. Judging a group on the final state needs its neighbours welded too (a
// seam joins an edge only once both of its ends are merged), so every group starts welded and groups
// that fail are taken apart until none fails; a pass over the whole mesh then unwelds any group whose
// joined edges would make a piece non-orientable, and the local rule runs again on its neighbours.
// Vertices inside the surface (on no boundary edge) are never welded: a closed mesh with a vertex
// stored twice, or a scan whose quantised positions coincide, stays as stored.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <tuple>

#include "core/mesh/intake_steps.h"
#include "core/mesh/union_find.h"
#include "core/mesh/vector_math.h"

namespace flatcut::intake_steps {
namespace {

// Disjoint sets of faces that also keep, per face, whether its orientation differs from its set's
// root: the relation "these two faces must agree / must differ" across their shared edge.
class OrientationSets {
 public:
  explicit OrientationSets(std::size_t count) : parent_(count), flip_(count, 0) {
    std::iota(parent_.begin(), parent_.end(), 0u);
  }

  // Records that faces a and b differ in orientation iff `differ`; false when that contradicts what is
  // already recorded (the faces' piece would be non-orientable).
  bool relate(std::uint32_t a, std::uint32_t b, bool differ) {
    const auto [root_a, flip_a] = find(a);
    const auto [root_b, flip_b] = find(b);
    const std::uint8_t wanted = differ ? 1 : 0;
    if (root_a == root_b) return (flip_a ^ flip_b) == wanted;
    parent_[root_b] = root_a;
    flip_[root_b] = flip_a ^ flip_b ^ wanted;
    return true;
  }

 private:
  std::pair<std::uint32_t, std::uint8_t> find(std::uint32_t x) {
    std::uint8_t flip = 0;
    std::uint32_t root = x;
    while (parent_[root] != root) {
      flip ^= flip_[root];
      root = parent_[root];
    }
    // Path compression: point every face on the way straight at the root, with its flip to the root.
    std::uint8_t left = flip;
    while (parent_[x] != x) {
      const std::uint32_t next = parent_[x];
      const std::uint8_t step = flip_[x];
      parent_[x] = root;
      flip_[x] = left;
      left ^= step;
      x = next;
    }
    return {root, flip};
  }

  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> flip_;
};

}  // namespace

std::vector<std::uint32_t> Intake::coincident_vertices() const {
  const std::size_t vertex_count = soup_.vertex_count();
  std::vector<std::uint32_t> first(vertex_count);
  std::iota(first.begin(), first.end(), 0u);
  if (options_.weld == WeldMode::tolerance && soup_.format != MeshFormat::stl) {
    const Vec3& low = used_low_;
    const double radius = options_.weld_tolerance * norm(minus(used_high_, used_low_));
    if (radius > 0.0) {
      // Cells one radius wide, keyed relative to the box's corner: a vertex's partners lie in its own
      // cell or the 26 around it. Cell indices stay below 1 / weld_tolerance per axis.
      using Cell = std::array<std::int64_t, 3>;
      auto cell_of = [&](std::uint32_t v) {
        Cell cell;
        for (std::size_t axis = 0; axis < 3; ++axis) {
          cell[axis] = static_cast<std::int64_t>(std::floor((position(v)[axis] - low[axis]) / radius));
        }
        return cell;
      };
      std::vector<std::pair<Cell, std::uint32_t>> by_cell;
      for (std::uint32_t v = 0; v < vertex_count; ++v) {
        if (referenced_[v]) by_cell.emplace_back(cell_of(v), v);
      }
      std::sort(by_cell.begin(), by_cell.end());
      UnionFind clusters(static_cast<std::uint32_t>(vertex_count));
      const double radius_squared = radius * radius;
      for (const auto& [cell, v] : by_cell) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          for (std::int64_t dy = -1; dy <= 1; ++dy) {
            for (std::int64_t dz = -1; dz <= 1; ++dz) {
              const Cell near{cell[0] + dx, cell[1] + dy, cell[2] + dz};
              auto it = std::lower_bound(by_cell.begin(), by_cell.end(), std::pair<Cell, std::uint32_t>{near, 0});
              for (; it != by_cell.end() && it->first == near; ++it) {
                if (it->second <= v) continue;
                const Vec3 d = minus(position(it->second), position(v));
                if (dot(d, d) <= radius_squared) clusters.unite(v, it->second);
              }
            }
          }
        }
      }
      // The union-find's root is its set's lowest vertex.
      for (std::uint32_t v = 0; v < vertex_count; ++v) first[v] = clusters.find(v);
      return first;
    }
  }
  // Bit-identical positions: an open-addressing hash on the coordinate bits; -0.0 and 0.0 are the same.
  std::size_t capacity = 16;
  while (capacity < 2 * vertex_count) capacity *= 2;
  std::vector<std::uint32_t> table(capacity, no_index);
  auto bits = [&](std::uint32_t v, int axis) {
    double c = position(v)[static_cast<std::size_t>(axis)];
    if (c == 0.0) c = 0.0;
    return std::bit_cast<std::uint64_t>(c);
  };
  auto same = [&](std::uint32_t a, std::uint32_t b) {
    return bits(a, 0) == bits(b, 0) && bits(a, 1) == bits(b, 1) && bits(a, 2) == bits(b, 2);
  };
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    if (!referenced_[v]) continue;
    std::uint64_t hash = bits(v, 0) * 0x9E3779B97F4A7C15ull;
    hash = (hash ^ (hash >> 29) ^ bits(v, 1)) * 0xBF58476D1CE4E5B9ull;
    hash = (hash ^ (hash >> 32) ^ bits(v, 2)) * 0x94D049BB133111EBull;
    hash ^= hash >> 31;
    for (std::size_t slot = hash & (capacity - 1);; slot = (slot + 1) & (capacity - 1)) {
      if (table[slot] == no_index) {
        table[slot] = v;
        break;
      }
      if (same(table[slot], v)) {
        first[v] = table[slot];
        break;
      }
    }
  }
  return first;
}

void Intake::weld_duplicate_positions() {
  const std::size_t vertex_count = soup_.vertex_count();
  coincident_first_ = coincident_vertices();
  const std::vector<std::uint32_t>& first = coincident_first_;
  weld_.resize(vertex_count);
  std::iota(weld_.begin(), weld_.end(), 0u);
  // STL stores every facet's corners separately: welding them all is how the format is read.
  const WeldMode mode = soup_.format == MeshFormat::stl ? WeldMode::exact : options_.weld;
  if (mode == WeldMode::exact) {
    weld_ = first;
  } else if (mode != WeldMode::off) {
    weld_where_it_repairs(first);
  }
  Elements merged;
  std::string first_detail;
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    if (first[v] == v || weld_[v] == v) continue;
    if (merged.vertices.empty()) {
      first_detail = vertex_name(v) + (mode == WeldMode::tolerance ? " lies within weld_tolerance of "
                                                                    : " has the same position as ") +
                     vertex_name(weld_[v]);
    }
    merged.vertices.push_back(v);
  }
  if (merged.vertices.empty()) return;
  for (Triangle& t : triangles_) {
    for (std::uint32_t& v : t) v = weld_[v];
  }
  const auto count = merged.vertices.size();
  if (soup_.format != MeshFormat::stl) {
    add_defect({DefectKind::duplicate_vertex_position, count, merged, first_detail});
  }
  add_repair(RepairKind::merged_vertices, std::move(merged), count,
             std::to_string(count) + (mode == WeldMode::tolerance ? " vertices welded into a nearby earlier vertex"
                                                                  : " vertices welded into an earlier vertex at the same position"));
}

void Intake::count_coincident_vertices_kept() {
  const std::size_t vertex_count = soup_.vertex_count();
  std::vector<std::uint8_t> in_cluster(vertex_count, 0);
  bool any = false;
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    if (coincident_first_[v] == v) continue;
    in_cluster[v] = in_cluster[coincident_first_[v]] = 1;
    any = true;
  }
  if (!any) return;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> cluster_vertices;  // (cluster's first, final vertex)
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    if (in_cluster[v]) cluster_vertices.emplace_back(coincident_first_[v], weld_[v]);
  }
  std::sort(cluster_vertices.begin(), cluster_vertices.end());
  cluster_vertices.erase(std::unique(cluster_vertices.begin(), cluster_vertices.end()), cluster_vertices.end());
  std::uint64_t kept = 0;
  for (std::size_t i = 1; i < cluster_vertices.size(); ++i) kept += cluster_vertices[i].first == cluster_vertices[i - 1].first;
  report_.coincident_vertices_kept = kept;
}

void Intake::weld_where_it_repairs(const std::vector<std::uint32_t>& first) {
  const auto vertex_count = static_cast<std::uint32_t>(soup_.vertex_count());
  const auto triangle_count = static_cast<std::uint32_t>(triangles_.size());
  // Clusters of coincident vertices, as lists (CSR, in vertex order): cluster c is
  // cluster_members[cluster_start[c] .. cluster_start[c+1]).
  std::vector<std::uint32_t> cluster_of(vertex_count, no_index);
  std::vector<std::uint32_t> cluster_start{0};
  std::vector<std::uint32_t> cluster_members;
  {
    std::vector<std::uint32_t> size(vertex_count, 0);
    for (std::uint32_t v = 0; v < vertex_count; ++v) ++size[first[v]];
    std::vector<std::uint32_t> slot(vertex_count, no_index);
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
      if (first[v] != v || size[v] < 2) continue;
      slot[v] = static_cast<std::uint32_t>(cluster_start.size() - 1);
      cluster_start.push_back(cluster_start.back() + size[v]);
    }
    cluster_members.resize(cluster_start.back());
    std::vector<std::uint32_t> fill(cluster_start.begin(), cluster_start.end() - 1);
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
      const std::uint32_t cluster = slot[first[v]];
      if (cluster == no_index) continue;
      cluster_of[v] = cluster;
      cluster_members[fill[cluster]++] = v;
    }
  }
  const auto cluster_count = static_cast<std::uint32_t>(cluster_start.size() - 1);
  if (cluster_count == 0) return;

  // The edges as stored: which vertices lie on the boundary, and on an edge of 3+ faces.
  const EdgeTable stored = build_edge_table(triangles_, vertex_count);
  std::vector<std::uint8_t> on_boundary(vertex_count, 0), on_non_manifold(vertex_count, 0);
  for (std::uint32_t e = 0; e + 1 < stored.offsets.size(); ++e) {
    for (std::uint32_t end : stored.ends[e]) {
      if (stored.face_count(e) == 1) on_boundary[end] = 1;
      if (stored.face_count(e) > 2) on_non_manifold[end] = 1;
    }
  }
  // Faces around each vertex.
  const CornersByVertex around = group_corners_by_vertex(triangles_, vertex_count);

  // Start with every cluster's boundary vertices welded into its lowest boundary vertex.
  std::vector<std::uint32_t>& target = weld_;
  auto weld_cluster = [&](std::uint32_t c) {
    std::uint32_t into = no_index;
    for (std::uint32_t i = cluster_start[c]; i < cluster_start[c + 1]; ++i) {
      const std::uint32_t v = cluster_members[i];
      if (!on_boundary[v] || on_non_manifold[v]) continue;
      if (into == no_index) into = v;
      target[v] = into;
    }
  };
  auto welds_anything = [&](std::uint32_t c) {
    for (std::uint32_t i = cluster_start[c]; i < cluster_start[c + 1]; ++i) {
      if (target[cluster_members[i]] != cluster_members[i]) return true;
    }
    return false;
  };
  auto unweld_cluster = [&](std::uint32_t c) {
    for (std::uint32_t i = cluster_start[c]; i < cluster_start[c + 1]; ++i) target[cluster_members[i]] = cluster_members[i];
  };
  for (std::uint32_t c = 0; c < cluster_count; ++c) weld_cluster(c);

  // Settles cluster c in the current state of its neighbours; true if its welds changed. A weld that
  // collapses a face, repeats a face, or joins stored edges other than two boundary edges into one
  // unwelds the whole cluster. Otherwise each fan of faces around a merged vertex keeps together the
  // members whose faces it holds, and members sharing no fan are welded apart (into the lowest of
  // each set): two panels touching only at a corner stay apart, while a vertex stored three times
  // where two seams meet keeps both joins.
  struct Corner {
    std::uint32_t face;
    std::uint32_t member;  // index of the face's corner vertex in the cluster's list
  };
  struct Incidence {
    std::uint32_t into;         // the merged vertex
    std::uint32_t other;        // the edge's far end, welded
    std::uint32_t stored_edge;  // the stored edge it came from
    std::uint32_t corner;       // index into `corners`
  };
  std::vector<std::uint8_t> is_merged;
  std::vector<Corner> corners;
  std::vector<Incidence> incidences;
  std::vector<std::array<std::uint32_t, 3>> far_pairs;
  auto settle_cluster = [&](std::uint32_t c) {
    const std::uint32_t begin = cluster_start[c], end = cluster_start[c + 1];
    // A member is merged if it was welded into another or another into it.
    is_merged.assign(end - begin, 0);
    for (std::uint32_t i = begin; i < end; ++i) {
      const std::uint32_t v = cluster_members[i];
      if (target[v] == v) continue;
      is_merged[i - begin] = 1;
      is_merged[static_cast<std::size_t>(std::lower_bound(cluster_members.begin() + begin, cluster_members.begin() + end, target[v]) -
                                         (cluster_members.begin() + begin))] = 1;
    }
    corners.clear();
    incidences.clear();
    far_pairs.clear();
    for (std::uint32_t i = begin; i < end; ++i) {
      const std::uint32_t v = cluster_members[i];
      if (!is_merged[i - begin]) continue;
      for (std::uint32_t k = around.start[v]; k < around.start[v + 1]; ++k) {
        const std::uint32_t f = around.face(k);
        const Triangle& t = triangles_[f];
        const std::uint32_t at = t[0] == v ? 0 : t[1] == v ? 1 : 2;
        const std::uint32_t into = target[v];
        for (std::uint32_t j = 1; j < 3; ++j) {
          if (target[t[(at + j) % 3]] == into) {
            unweld_cluster(c);  // two corners of one face merge: the face would collapse
            return true;
          }
        }
        const std::uint32_t next = (at + 1) % 3, previous = (at + 2) % 3;
        const auto corner = static_cast<std::uint32_t>(corners.size());
        corners.push_back({f, i - begin});
        incidences.push_back({into, target[t[next]], stored.halfedge_edge[3 * f + at], corner});
        incidences.push_back({into, target[t[previous]], stored.halfedge_edge[3 * f + previous], corner});
        far_pairs.push_back({into, std::min(target[t[next]], target[t[previous]]), std::max(target[t[next]], target[t[previous]])});
      }
    }
    if (corners.empty()) return false;
    std::sort(far_pairs.begin(), far_pairs.end());
    if (std::adjacent_find(far_pairs.begin(), far_pairs.end()) != far_pairs.end()) {
      unweld_cluster(c);  // a face would repeat another's vertices
      return true;
    }
    std::sort(incidences.begin(), incidences.end(), [](const Incidence& a, const Incidence& b) {
      return std::tie(a.into, a.other, a.stored_edge) < std::tie(b.into, b.other, b.stored_edge);
    });
    UnionFind fans(static_cast<std::uint32_t>(corners.size()));
    for (std::size_t i = 0; i < incidences.size();) {
      std::size_t j = i;
      while (j < incidences.size() && incidences[j].into == incidences[i].into && incidences[j].other == incidences[i].other) ++j;
      const bool joined = incidences[j - 1].stored_edge != incidences[i].stored_edge;
      if (joined && (j - i != 2 || stored.face_count(incidences[i].stored_edge) != 1 ||
                     stored.face_count(incidences[i + 1].stored_edge) != 1)) {
        unweld_cluster(c);  // the edge would not be two boundary edges made one
        return true;
      }
      if (j - i == 2) fans.unite(incidences[i].corner, incidences[i + 1].corner);
      i = j;
    }
    // Members sharing a fan weld together; the rest part.
    UnionFind sets(end - begin);
    std::vector<std::uint32_t> fan_member(corners.size(), no_index);
    for (std::uint32_t k = 0; k < corners.size(); ++k) {
      std::uint32_t& first_member = fan_member[fans.find(k)];
      if (first_member == no_index) first_member = corners[k].member;
      sets.unite(first_member, corners[k].member);
    }
    bool changed = false;
    for (std::uint32_t i = begin; i < end; ++i) {
      const std::uint32_t v = cluster_members[i];
      if (!is_merged[i - begin]) continue;
      const std::uint32_t into = cluster_members[begin + sets.find(i - begin)];  // a set's root is its lowest
      if (target[v] != into) {
        target[v] = into;
        changed = true;
      }
    }
    return changed;
  };

  // Neighbouring clusters: those of the vertices sharing a face with one of c's.
  std::vector<std::uint32_t> pending;
  std::vector<std::uint8_t> is_pending(cluster_count, 1);
  pending.resize(cluster_count);
  std::iota(pending.begin(), pending.end(), 0u);
  auto recheck_neighbours = [&](std::uint32_t c) {
    for (std::uint32_t i = cluster_start[c]; i < cluster_start[c + 1]; ++i) {
      const std::uint32_t v = cluster_members[i];
      for (std::uint32_t k = around.start[v]; k < around.start[v + 1]; ++k) {
        for (std::uint32_t w : triangles_[around.face(k)]) {
          const std::uint32_t neighbour = cluster_of[w];
          if (neighbour == no_index || neighbour == c || is_pending[neighbour]) continue;
          is_pending[neighbour] = 1;
          pending.push_back(neighbour);
        }
      }
    }
  };
  auto settle = [&] {
    while (!pending.empty()) {
      const std::uint32_t c = pending.back();
      pending.pop_back();
      is_pending[c] = 0;
      if (settle_cluster(c)) recheck_neighbours(c);
    }
  };
  settle();

  // Orientability, over the whole mesh: the stored two-face edges relate their faces first (a piece
  // that is non-orientable as stored is the input's defect, reported later), then each joined edge; a
  // cluster whose joined edge contradicts what is known is unwelded, and the local rule re-run.
  for (;;) {
    std::vector<Triangle> welded = triangles_;
    for (Triangle& t : welded) {
      for (std::uint32_t& v : t) v = target[v];
    }
    const EdgeTable edges = build_edge_table(welded, vertex_count);
    OrientationSets orientation(triangle_count);
    std::vector<std::uint32_t> joined_edges;
    for (std::uint32_t e = 0; e + 1 < edges.offsets.size(); ++e) {
      if (edges.face_count(e) != 2) continue;
      const std::uint32_t a = edges.halfedges[edges.offsets[e]], b = edges.halfedges[edges.offsets[e] + 1];
      if (stored.halfedge_edge[a] != stored.halfedge_edge[b]) {
        joined_edges.push_back(e);
        continue;
      }
      orientation.relate(a / 3, b / 3, halfedge_from(welded, a) == halfedge_from(welded, b));
    }
    bool contradiction = false;
    std::vector<std::uint8_t> unwelded(cluster_count, 0);  // this pass: their joined edges are gone
    auto gone = [&](std::uint32_t v) { return cluster_of[v] != no_index && unwelded[cluster_of[v]]; };
    for (std::uint32_t e : joined_edges) {
      if (gone(edges.ends[e][0]) || gone(edges.ends[e][1])) continue;
      const std::uint32_t a = edges.halfedges[edges.offsets[e]], b = edges.halfedges[edges.offsets[e] + 1];
      if (orientation.relate(a / 3, b / 3, halfedge_from(welded, a) == halfedge_from(welded, b))) continue;
      contradiction = true;
      // One end at least is a weld (the other may be a vertex both stored edges shared already).
      for (std::uint32_t end : {edges.ends[e][1], edges.ends[e][0]}) {
        const std::uint32_t c = cluster_of[end];
        if (c == no_index || !welds_anything(c)) continue;
        unweld_cluster(c);
        unwelded[c] = 1;
        recheck_neighbours(c);
        break;
      }
    }
    if (!contradiction) break;
    settle();
  }
}

}  // namespace flatcut::intake_steps
