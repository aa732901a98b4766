// The intake's topology steps: non-manifold edges, orientation and components, fans, the OpenMesh mesh.
#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>

#include "core/mesh/component_summary.h"
#include "core/mesh/union_find.h"
#include "core/mesh/vector_math.h"
#include "core/mesh/intake_steps.h"

namespace flatcut::intake_steps {

UnionFind Intake::face_patches() const {
  UnionFind patches(static_cast<std::uint32_t>(triangles_.size()));
  for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
    if (edges_.face_count(e) == 2) patches.unite(edges_.halfedges[edges_.offsets[e]] / 3, edges_.halfedges[edges_.offsets[e] + 1] / 3);
  }
  return patches;
}

UnionFind Intake::corner_fans() const {
  const auto corner_count = static_cast<std::uint32_t>(3 * triangles_.size());
  UnionFind fans(corner_count);
  for (std::uint32_t h = 0; h < corner_count; ++h) {
    const std::uint32_t other = twin(h);
    if (other == no_index || other < h) continue;
    // Corner h sits at h's start vertex; the twin's next corner sits at the same vertex (and vice versa),
    // whichever way the two faces were oriented in the file.
    const std::uint32_t next_h = 3 * (h / 3) + (h % 3 + 1) % 3;
    const std::uint32_t next_other = 3 * (other / 3) + (other % 3 + 1) % 3;
    const bool same_direction = halfedge_from(triangles_, h) == halfedge_from(triangles_, other);
    fans.unite(h, same_direction ? other : next_other);
    fans.unite(next_h, same_direction ? next_other : other);
  }
  return fans;
}

// A sheet pairing is only sound if every face detached at the edge ends up, at one end at least, in
// another fan than the pair: otherwise the split vertices would give that edge three faces again (three
// pages whose faces meet around both ends by other routes). Such edges lose their pairs; when an edge
// in conflict has none, the pairs at the split edges around its ends go, until no conflict is left.
// Two faces that end up sharing both split vertices without a pair become one, if their directions
// allow; two that run the same way are a conflict too.
void Intake::drop_unsound_sheets(const std::vector<std::uint32_t>& split_edges) {
  if (split_edges.empty()) return;
  std::vector<std::vector<std::uint32_t>> split_edges_at(soup_.vertex_count());
  for (std::uint32_t e : split_edges) {
    for (std::uint32_t end : edges_.ends[e]) split_edges_at[end].push_back(e);
  }
  auto unpair_edge = [&](std::uint32_t e) {
    bool any = false;
    for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) {
      std::uint32_t& partner = twin_[edges_.halfedges[i]];
      any = any || partner != no_index;
      partner = no_index;
    }
    return any;
  };
  struct Side {
    std::uint32_t from_fan, to_fan, halfedge;
  };
  std::vector<Side> sides;
  // The split edges whose faces would not make sound mesh edges; with `adopt`, two faces left sharing
  // a mesh edge the right way round become a sheet instead (joined by their fans at both ends, they
  // must agree in orientation).
  auto unsound_edges = [&](UnionFind& fans, bool adopt) {
    std::vector<std::uint32_t> conflicts;
    for (std::uint32_t e : split_edges) {
      sides.clear();
      for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) {
        const std::uint32_t h = edges_.halfedges[i];
        std::uint32_t from_fan = fans.find(h), to_fan = fans.find(3 * (h / 3) + (h % 3 + 1) % 3);
        if (halfedge_from(triangles_, h) != edges_.ends[e][0]) std::swap(from_fan, to_fan);
        sides.push_back({from_fan, to_fan, h});
      }
      std::sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) {
        return std::tie(a.from_fan, a.to_fan) < std::tie(b.from_fan, b.to_fan);
      });
      for (std::size_t i = 0; i < sides.size();) {
        std::size_t j = i;
        while (j < sides.size() && sides[j].from_fan == sides[i].from_fan && sides[j].to_fan == sides[i].to_fan) ++j;
        // One mesh edge: sound if it holds one face, a sheet, or two faces that run over it in
        // opposite directions (a pair's faces share their fans at both ends, so a group of two with
        // a face paired holds its pair).
        if (j - i == 2) {
          const std::uint32_t a = sides[i].halfedge, b = sides[i + 1].halfedge;
          if (halfedge_from(triangles_, a) != halfedge_from(triangles_, b)) {
            if (adopt && twin_[a] == no_index) {
              twin_[a] = b;
              twin_[b] = a;
            }
            i = j;
            continue;
          }
        }
        if (j - i > 1) {
          conflicts.push_back(e);
          break;
        }
        i = j;
      }
    }
    return conflicts;
  };
  for (;;) {
    UnionFind fans = corner_fans();
    const std::vector<std::uint32_t> conflicts = unsound_edges(fans, false);
    if (conflicts.empty()) {
      unsound_edges(fans, true);
      return;
    }
    bool changed = false;
    for (std::uint32_t e : conflicts) {
      if (unpair_edge(e)) {
        changed = true;
        continue;
      }
      for (std::uint32_t end : edges_.ends[e]) {
        for (std::uint32_t near : split_edges_at[end]) changed = unpair_edge(near) || changed;
      }
    }
    if (!changed) {
      // Every pair near the conflicts is gone: drop them all rather than leave an unsound one.
      for (std::uint32_t e : split_edges) changed = unpair_edge(e) || changed;
      if (!changed) return;
    }
  }
}

std::int64_t Intake::corner_texture(std::uint32_t t, std::uint32_t v) const {
  const std::size_t p = triangle_source_[t];
  for (std::uint64_t c = soup_.polygon_offsets[p]; c < soup_.polygon_offsets[p + 1]; ++c) {
    if (weld_[static_cast<std::size_t>(soup_.polygon_vertices[c])] == v) return soup_.corner_textures[c];
  }
  return -1;
}

// At an edge of three or more faces, the faces are paired into sheets. Two faces may stay joined when
// they run over the edge in opposite directions (consistently oriented) and open at least a right
// angle. Which pair is chosen must agree along a junction line (a pocket's two layers meeting the
// garment along one seam open within a few degrees of each other, so an edge-by-edge choice would
// flip between them and stitch the layers into each other): each edge first votes for the patches
// (regions joined by ordinary edges) its flattest pair joins, and then every edge joins the pairs of
// patches with the most votes, the flattest first, the rest of its faces detached.
void Intake::find_non_manifold_edges() {
  Defect non_manifold{DefectKind::non_manifold_edge, 0, {}, {}};
  twin_.assign(3 * triangles_.size(), no_index);
  for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
    if (edges_.face_count(e) != 2) continue;
    const std::uint32_t first = edges_.halfedges[edges_.offsets[e]], second = edges_.halfedges[edges_.offsets[e] + 1];
    twin_[first] = second;
    twin_[second] = first;
  }
  struct Pairing {
    double flatness;  // 180 degrees less the opening, in radians
    std::uint32_t first, second;  // halfedges
    std::uint64_t patches;        // the two faces' patches, as one key
    bool same_texture = false;    // with pair_by_texture: one texture chart continues across the edge
    std::uint32_t votes = 0;
  };
  const bool by_texture = options_.pair_by_texture && !soup_.corner_textures.empty();
  // Whether halfedges h and g (running opposite ways over one edge) name the same texture vertices at
  // both of its ends.
  const auto same_texture = [&](std::uint32_t h, std::uint32_t g) {
    const std::uint32_t from = halfedge_from(triangles_, h), to = halfedge_to(triangles_, h);
    const std::int64_t at_from = corner_texture(h / 3, from), at_to = corner_texture(h / 3, to);
    return at_from >= 0 && at_to >= 0 && at_from == corner_texture(g / 3, from) && at_to == corner_texture(g / 3, to);
  };
  std::vector<Pairing> pairings;  // per split edge, its candidate pairs: split_start[i] .. split_start[i+1]
  std::vector<std::uint32_t> split_start{0};
  struct Page {
    std::uint32_t halfedge;
    bool forward;    // runs from the edge's smaller vertex to its larger
    Vec3 direction;  // from the edge towards the face's far corner, across the edge's axis
  };
  std::vector<Page> pages;
  if (!edges_.any_shared_edge()) return;  // a manifold mesh, as most are, has nothing more to do here
  UnionFind patches = face_patches();
  std::vector<std::uint32_t> split_edges;
  for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
    const std::uint32_t faces = edges_.face_count(e);
    if (faces <= 2) continue;
    split_edges.push_back(e);
    const auto [low, high] = edges_.ends[e];
    const Vec3 axis = minus(position(high), position(low));
    const double axis_squared = dot(axis, axis);
    pages.clear();
    for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) {
      const std::uint32_t h = edges_.halfedges[i];
      const Vec3 to_far = minus(position(opposite_corner(h)), position(low));
      const double along = dot(to_far, axis) / axis_squared;
      pages.push_back({h, halfedge_from(triangles_, h) == low,
                       minus(to_far, {along * axis[0], along * axis[1], along * axis[2]})});
    }
    for (std::uint32_t i = 0; i < pages.size(); ++i) {
      for (std::uint32_t j = i + 1; j < pages.size(); ++j) {
        if (pages[i].forward == pages[j].forward) continue;
        const double lengths = norm(pages[i].direction) * norm(pages[j].direction);
        if (!(lengths > 0.0)) continue;
        const double opening = std::acos(std::clamp(dot(pages[i].direction, pages[j].direction) / lengths, -1.0, 1.0));
        // Faces that fold onto each other are no sheet, unless the file's own chart runs across them.
        const bool one_chart = by_texture && same_texture(pages[i].halfedge, pages[j].halfedge);
        if (opening < M_PI / 2 && !one_chart) continue;
        const std::uint64_t p = patches.find(pages[i].halfedge / 3), q = patches.find(pages[j].halfedge / 3);
        pairings.push_back({M_PI - opening, pages[i].halfedge, pages[j].halfedge, std::min(p, q) << 32 | std::max(p, q), one_chart});
      }
    }
    split_start.push_back(static_cast<std::uint32_t>(pairings.size()));
    if (non_manifold.count++ == 0) {
      non_manifold.detail = edge_name(edges_.ends[e]) + " is shared by " + std::to_string(faces) + " faces";
    }
    non_manifold.elements.edges.push_back(edges_.ends[e]);
  }
  // Takes an edge's pairs in `order`, each face joined at most once.
  auto pair_greedily = [&](std::size_t edge, auto order, auto take) {
    std::sort(pairings.begin() + split_start[edge], pairings.begin() + split_start[edge + 1], order);
    for (std::uint32_t i = split_start[edge]; i < split_start[edge + 1]; ++i) {
      const Pairing& pairing = pairings[i];
      if (twin_[pairing.first] != no_index || twin_[pairing.second] != no_index) continue;
      twin_[pairing.first] = pairing.second;
      twin_[pairing.second] = pairing.first;
      take(pairing);
    }
  };
  // With pair_by_texture a pair that one texture chart continues across comes first.
  auto flattest = [](const Pairing& a, const Pairing& b) {
    if (a.same_texture != b.same_texture) return a.same_texture;
    return std::tie(a.flatness, a.first, a.second) < std::tie(b.flatness, b.first, b.second);
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> votes;  // (patches, votes), sorted
  for (std::size_t edge = 0; edge < split_edges.size(); ++edge) {
    pair_greedily(edge, flattest, [&](const Pairing& pairing) { votes.emplace_back(pairing.patches, 1); });
  }
  std::sort(votes.begin(), votes.end());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> tally;
  for (const auto& [key, one] : votes) {
    if (tally.empty() || tally.back().first != key) tally.emplace_back(key, 0);
    tally.back().second += one;
  }
  for (Pairing& pairing : pairings) {
    auto it = std::lower_bound(tally.begin(), tally.end(), std::pair<std::uint64_t, std::uint32_t>{pairing.patches, 0});
    pairing.votes = it != tally.end() && it->first == pairing.patches ? it->second : 0;
  }
  for (std::uint32_t e : split_edges) {
    for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) twin_[edges_.halfedges[i]] = no_index;
  }
  for (std::size_t edge = 0; edge < split_edges.size(); ++edge) {
    pair_greedily(
        edge,
        [&](const Pairing& a, const Pairing& b) {
          if (a.same_texture != b.same_texture) return a.same_texture;
          return a.votes != b.votes ? a.votes > b.votes : flattest(a, b);
        },
        [](const Pairing&) {});
  }
  drop_unsound_sheets(split_edges);
  std::uint64_t detached_faces = 0;
  for (std::uint32_t e : split_edges) {
    for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) detached_faces += twin_[edges_.halfedges[i]] == no_index;
  }
  const auto count = non_manifold.count;
  Elements split = non_manifold.elements;
  add_defect(std::move(non_manifold));
  add_repair(RepairKind::split_nonmanifold_edges, std::move(split), count,
             std::to_string(count) + " edges with more than two faces split into sheets: the faces that continue "
             "each other stay joined in pairs, " + std::to_string(detached_faces) + " faces in all detached there");
}

// Breadth-first over faces joined by two-face edges: labels components and gives every face the
// orientation of its component's majority. A face that would need both orientations makes its
// component non-orientable.
void Intake::orient_and_label_components() {
  const auto triangle_count = static_cast<std::uint32_t>(triangles_.size());
  triangle_component_.assign(triangle_count, no_index);
  flipped_.assign(triangle_count, false);
  std::vector<std::uint32_t> queue;
  std::uint64_t inconsistent_edges = 0;
  std::string inconsistent_detail;
  Defect non_orientable{DefectKind::non_orientable, 0, {}, {}};
  for (std::uint32_t seed = 0; seed < triangle_count; ++seed) {
    if (triangle_component_[seed] != no_index) continue;
    const auto component = component_count_++;
    triangle_component_[seed] = component;
    queue.assign(1, seed);
    bool orientable = true;
    std::size_t flips = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t t = queue[head];
      for (std::uint32_t k = 0; k < 3; ++k) {
        const std::uint32_t h = 3 * t + k;
        const std::uint32_t other = twin(h);
        if (other == no_index) continue;
        const bool same_direction = halfedge_from(triangles_, h) == halfedge_from(triangles_, other);
        const std::uint32_t u = other / 3;
        const bool wanted = flipped_[t] != same_direction;
        if (same_direction && t < u) {
          if (inconsistent_edges++ == 0) {
            inconsistent_detail = face_name(triangle_source_[t]) + " and " + face_name(triangle_source_[u]) +
                                  " run over their shared edge in the same direction";
          }
        }
        if (triangle_component_[u] == no_index) {
          triangle_component_[u] = component;
          flipped_[u] = wanted;
          flips += wanted ? 1 : 0;
          queue.push_back(u);
        } else if (flipped_[u] != wanted && orientable) {
          orientable = false;
          if (non_orientable.count++ == 0) {
            non_orientable.detail = "the piece containing " + face_name(triangle_source_[u]) +
                                    " is non-orientable (a Moebius band or similar): it cannot be flattened";
          }
          non_orientable.elements.faces.push_back(triangle_source_[u]);
        }
      }
    }
    if (2 * flips > queue.size()) {
      for (std::uint32_t t : queue) flipped_[t] = !flipped_[t];
    }
  }
  // A piece that exact welding closed into a Moebius band was orientable as stored: say so.
  const bool welded = std::any_of(report_.repairs.begin(), report_.repairs.end(),
                                  [](const Repair& r) { return r.kind == RepairKind::merged_vertices; });
  if (non_orientable.count > 0 && welded && options_.weld == WeldMode::exact && soup_.format != MeshFormat::stl) {
    non_orientable.detail += ", once coincident vertices were welded (weld=exact welds every one; weld=auto "
                             "only where the result stays orientable)";
  }
  add_defect(std::move(non_orientable));
  refuse_if(false);
  Elements reoriented;
  for (std::uint32_t t = 0; t < triangle_count; ++t) {
    if (flipped_[t]) reoriented.faces.push_back(triangle_source_[t]);
  }
  const auto count = reoriented.faces.size();
  if (inconsistent_edges > 0) {
    add_defect({DefectKind::inconsistent_orientation, inconsistent_edges, reoriented, inconsistent_detail});
  }
  add_repair(RepairKind::reoriented_faces, std::move(reoriented), count,
             std::to_string(count) + " faces reoriented to agree with their piece");
}

// Gives every fan of faces around a vertex its own mesh vertex (splitting bowties and the ends of split
// edges) and drops unused vertices, numbering the mesh vertices in the order of the user's vertices.
void Intake::split_fans_and_compact() {
  const auto corner_count = static_cast<std::uint32_t>(3 * triangles_.size());
  UnionFind fans = corner_fans();
  const std::size_t vertex_count = soup_.vertex_count();
  const CornersByVertex grouped = group_corners_by_vertex(triangles_, vertex_count);
  const std::vector<std::uint32_t>& start = grouped.start;
  const std::vector<std::uint32_t>& corners = grouped.corners;
  std::vector<bool> on_non_manifold_edge(vertex_count, false);
  for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
    if (edges_.face_count(e) > 2) on_non_manifold_edge[edges_.ends[e][0]] = on_non_manifold_edge[edges_.ends[e][1]] = true;
  }

  std::vector<bool> weld_target(vertex_count, false);
  for (std::uint32_t v = 0; v < vertex_count; ++v) weld_target[weld_[v]] = weld_target[weld_[v]] || weld_[v] != v;

  corner_vertex_.assign(corner_count, no_index);
  Defect bowtie{DefectKind::non_manifold_vertex, 0, {}, {}};
  Elements split_vertices;
  std::uint64_t copies = 0;
  std::vector<std::uint32_t> roots;
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    roots.clear();
    for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
      const std::uint32_t root = fans.find(corners[i]);
      auto found = std::find(roots.begin(), roots.end(), root);
      const auto fan = static_cast<std::size_t>(found - roots.begin());
      if (found == roots.end()) {
        roots.push_back(root);
        mesh_.source_vertex.push_back(v);
      }
      corner_vertex_[corners[i]] = static_cast<std::uint32_t>(mesh_.source_vertex.size() - roots.size() + fan);
    }
    if (roots.size() <= 1) continue;
    copies += roots.size() - 1;
    split_vertices.vertices.push_back(v);
    // Fans meeting at a split edge, or brought together by welding, are the repairs' own doing.
    if (on_non_manifold_edge[v] || weld_target[v]) continue;
    if (bowtie.count++ == 0) {
      bowtie.detail = vertex_name(v) + " joins " + std::to_string(roots.size()) +
                      " separate fans of faces (a bowtie or pinch)";
    }
    bowtie.elements.vertices.push_back(v);
  }
  add_defect(std::move(bowtie));
  add_repair(RepairKind::split_nonmanifold_vertices, std::move(split_vertices), copies,
             std::to_string(copies) +
                 " vertex copies made, one per extra fan of faces (including fans that welding or edge"
                 " splitting brought together)");
  check_vertex_limit(mesh_.source_vertex.size(), options_.limits, "the cleaned mesh");

  Defect unreferenced{DefectKind::unreferenced_vertex, 0, {}, {}};
  Elements removed;
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    if (start[v] != start[v + 1] || weld_[v] != v) continue;
    removed.vertices.push_back(v);
    if (referenced_[v]) continue;
    if (unreferenced.count++ == 0) unreferenced.detail = vertex_name(v) + " is used by no face";
    unreferenced.elements.vertices.push_back(v);
  }
  add_defect(std::move(unreferenced));
  const auto count = removed.vertices.size();
  add_repair(RepairKind::removed_unreferenced, std::move(removed), count,
             std::to_string(count) + " vertices used by no remaining face removed");
}

namespace {

// The halfedge connectivity OpenMesh's PolyConnectivity::add_face (9.0) builds, face by face, written
// straight into the mesh's arrays: the same edge numbering, next links and vertex halfedges, so every
// later stage sees the mesh it saw when the intake called add_face, bit for bit
// (tests/core/intake_test.cpp compares the two). What add_face finds by circling a vertex
// (find_halfedge), and its handle checks, cost a third of the intake; the intake knows the edge already:
// it exists when its twin's face came earlier.
class Connectivity {
 public:
  // `mesh` is empty; it gets its vertices, `edge_count` edges and `face_count` faces.
  Connectivity(TriMesh& mesh, std::size_t vertex_count, std::size_t edge_count, std::size_t face_count)
      : mesh_(mesh) {
    mesh_.resize(vertex_count, edge_count, face_count);
  }

  // add_face(corners) as face number `face`, where existing[i] is corner i's outgoing halfedge to
  // corner i+1 if that edge exists already (no_index if not); returns the face's halfedges and throws
  // where add_face would fail.
  std::array<std::uint32_t, 3> add_face(std::uint32_t face, const std::array<std::uint32_t, 3>& corners,
                                        std::array<std::uint32_t, 3> halfedge) {
    std::array<bool, 3> is_new{}, needs_adjust{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!is_boundary_vertex(corners[i])) fail("complex vertex");
      is_new[i] = halfedge[i] == no_index;
      if (!is_new[i] && (!is_boundary(halfedge[i]) || to_vertex(halfedge[i]) != corners[(i + 1) % 3])) {
        fail("complex edge");
      }
    }
    // add_face's next-halfedge cache: (halfedge, its next), at most 3 per corner in each loop. Left
    // uninitialised: zeroing it cost a sixth of the build.
    struct Link {
      std::uint32_t halfedge, next;
    };
    std::size_t cached = 0;
    Link next_cache[18];
    for (std::size_t i = 0, ii = 1; i < 3; ++i, ii = (ii + 1) % 3) {
      if (is_new[i] || is_new[ii]) continue;
      const std::uint32_t inner_prev = halfedge[i], inner_next = halfedge[ii];
      if (next(inner_prev) == inner_next) continue;
      // Relink the patch between them into a free gap around the vertex.
      std::uint32_t boundary_prev = opposite(inner_next);
      do boundary_prev = opposite(next(boundary_prev));
      while (!is_boundary(boundary_prev) || boundary_prev == inner_prev);
      const std::uint32_t boundary_next = next(boundary_prev);
      if (boundary_next == inner_next) fail("patch re-linking failed");
      next_cache[cached++] = {boundary_prev, next(inner_prev)};
      next_cache[cached++] = {prev(inner_next), boundary_next};
      next_cache[cached++] = {inner_prev, inner_next};
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (is_new[i]) halfedge[i] = new_edge(corners[i], corners[(i + 1) % 3]);
    }
    const OpenMesh::FaceHandle face_handle(static_cast<int>(face));
    mesh_.set_halfedge_handle(face_handle, handle(halfedge[2]));
    for (std::size_t i = 0, ii = 1; i < 3; ++i, ii = (ii + 1) % 3) {
      const std::uint32_t vertex = corners[ii];
      const std::uint32_t inner_prev = halfedge[i], inner_next = halfedge[ii];
      const int id = (is_new[i] ? 1 : 0) | (is_new[ii] ? 2 : 0);
      if (id != 0) {
        const std::uint32_t outer_prev = opposite(inner_next), outer_next = opposite(inner_prev);
        switch (id) {
          case 1:  // prev is new, next is old
            next_cache[cached++] = {prev(inner_next), outer_next};
            set_vertex_halfedge(vertex, outer_next);
            break;
          case 2:  // next is new, prev is old
            next_cache[cached++] = {outer_prev, next(inner_prev)};
            set_vertex_halfedge(vertex, next(inner_prev));
            break;
          default:  // both new
            if (vertex_halfedge(vertex) == no_index) {
              set_vertex_halfedge(vertex, outer_next);
              next_cache[cached++] = {outer_prev, outer_next};
            } else {
              const std::uint32_t boundary_next = vertex_halfedge(vertex);
              next_cache[cached++] = {prev(boundary_next), outer_next};
              next_cache[cached++] = {outer_prev, boundary_next};
            }
        }
        next_cache[cached++] = {inner_prev, inner_next};
      } else {
        needs_adjust[ii] = vertex_halfedge(vertex) == inner_next;
      }
      mesh_.set_face_handle(handle(halfedge[i]), face_handle);
    }
    for (std::size_t i = 0; i < cached; ++i) {
      mesh_.set_next_halfedge_handle(handle(next_cache[i].halfedge), handle(next_cache[i].next));
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (needs_adjust[i]) adjust_outgoing_halfedge(corners[i]);
    }
    return halfedge;
  }

  // The halfedge of face f from corner i to corner i+1, as add_face returned it.
  std::uint32_t face_halfedge(std::uint32_t f, std::uint32_t i) const {
    const std::uint32_t last = index(mesh_.halfedge_handle(OpenMesh::FaceHandle(static_cast<int>(f))));
    return i == 2 ? last : i == 0 ? next(last) : prev(last);
  }

 private:
  static std::uint32_t opposite(std::uint32_t h) { return h ^ 1u; }
  static OpenMesh::HalfedgeHandle handle(std::uint32_t h) { return OpenMesh::HalfedgeHandle(static_cast<int>(h)); }
  static OpenMesh::VertexHandle vertex_handle(std::uint32_t v) { return OpenMesh::VertexHandle(static_cast<int>(v)); }
  static std::uint32_t index(OpenMesh::HalfedgeHandle h) { return h.is_valid() ? static_cast<std::uint32_t>(h.idx()) : no_index; }
  [[noreturn]] static void fail(const char* what) {
    // Every earlier step of the intake exists to make this impossible.
    throw std::logic_error(std::string("internal error: the cleaned mesh is not manifold (") + what + ")");
  }

  std::uint32_t next(std::uint32_t h) const { return index(mesh_.next_halfedge_handle(handle(h))); }
  std::uint32_t prev(std::uint32_t h) const { return index(mesh_.prev_halfedge_handle(handle(h))); }
  std::uint32_t to_vertex(std::uint32_t h) const { return static_cast<std::uint32_t>(mesh_.to_vertex_handle(handle(h)).idx()); }
  bool is_boundary(std::uint32_t h) const { return !mesh_.face_handle(handle(h)).is_valid(); }
  std::uint32_t vertex_halfedge(std::uint32_t v) const { return index(mesh_.halfedge_handle(vertex_handle(v))); }
  void set_vertex_halfedge(std::uint32_t v, std::uint32_t h) { mesh_.set_halfedge_handle(vertex_handle(v), handle(h)); }
  bool is_boundary_vertex(std::uint32_t v) const {
    const std::uint32_t h = vertex_halfedge(v);
    return h == no_index || is_boundary(h);
  }

  // ArrayKernel::new_edge on the edges resize made: halfedge 2e runs from `from` to `to`.
  std::uint32_t new_edge(std::uint32_t from, std::uint32_t to) {
    if (2 * edges_made_ + 1 >= 2 * mesh_.n_edges()) fail("more edges than counted");
    const std::uint32_t h = 2 * edges_made_++;
    mesh_.set_vertex_handle(handle(h), vertex_handle(to));
    mesh_.set_vertex_handle(handle(h + 1), vertex_handle(from));
    return h;
  }

  // Clockwise around the vertex from its halfedge (OpenMesh's vertex-outgoing circulator), the first
  // boundary halfedge becomes the vertex's.
  void adjust_outgoing_halfedge(std::uint32_t v) {
    const std::uint32_t start = vertex_halfedge(v);
    std::uint32_t h = start;
    do {
      if (is_boundary(h)) {
        set_vertex_halfedge(v, h);
        return;
      }
      h = next(opposite(h));
    } while (h != start);
  }

  TriMesh& mesh_;
  std::uint32_t edges_made_ = 0;
};

}  // namespace

void Intake::build_topology() {
  // Exact edge count: every sheet on a split edge gets an edge of its own there.
  std::size_t edge_count = 0;
  for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
    if (edges_.face_count(e) <= 2) {
      ++edge_count;
      continue;
    }
    for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) {
      const std::uint32_t h = edges_.halfedges[i];
      if (twin_[h] == no_index || twin_[h] > h) ++edge_count;
    }
  }
  TriMesh& topology = mesh_.topology;
  Connectivity connectivity(topology, mesh_.source_vertex.size(), edge_count, triangles_.size());
  for (std::uint32_t v = 0; v < mesh_.source_vertex.size(); ++v) {
    const Vec3& p = position(mesh_.source_vertex[v]);
    topology.set_point(OpenMesh::VertexHandle(static_cast<int>(v)), TriMesh::Point(p[0], p[1], p[2]));
  }
  // The oriented face's edge i (from its corner i to i+1) lies over halfedge k of triangles_, and back:
  // a flipped face runs over corners 0, 2, 1 and the edges of halfedges 2, 1, 0.
  auto swap_if_flipped = [&](std::uint32_t t, std::uint32_t k) { return flipped_[t] ? 2 - k : k; };
  for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
    std::array<std::uint32_t, 3> corners;
    for (std::uint32_t k = 0; k < 3; ++k) corners[k] = corner_vertex_[3 * t + k];
    if (flipped_[t]) std::swap(corners[1], corners[2]);
    std::array<std::uint32_t, 3> existing;
    for (std::uint32_t i = 0; i < 3; ++i) {
      const std::uint32_t other = twin(3 * t + swap_if_flipped(t, i));
      existing[i] = other != no_index && other / 3 < t
                        ? connectivity.face_halfedge(other / 3, swap_if_flipped(other / 3, other % 3)) ^ 1u
                        : no_index;
    }
    connectivity.add_face(t, corners, existing);
  }
  mesh_.source_face = std::move(triangle_source_);
  mesh_.face_component = std::move(triangle_component_);
}

}  // namespace flatcut::intake_steps
