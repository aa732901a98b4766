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
      std::uint32_t& partner = sheet_twin_[edges_.halfedges[i]];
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
            if (adopt && sheet_twin_[a] == no_index) {
              sheet_twin_[a] = b;
              sheet_twin_[b] = a;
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

// At an edge of three or more faces, the faces are paired into sheets. Two faces may stay joined when
// they run over the edge in opposite directions (consistently oriented) and open at least a right
// angle. Which pair is chosen must agree along a junction line (a pocket's two layers meeting the
// garment along one seam open within a few degrees of each other, so an edge-by-edge choice would
// flip between them and stitch the layers into each other): each edge first votes for the patches
// (regions joined by ordinary edges) its flattest pair joins, and then every edge joins the pairs of
// patches with the most votes, the flattest first, the rest of its faces detached.
void Intake::find_non_manifold_edges() {
  Defect non_manifold{DefectKind::non_manifold_edge, 0, {}, {}};
  sheet_twin_.assign(3 * triangles_.size(), no_index);
  struct Pairing {
    double flatness;  // 180 degrees less the opening, in radians
    std::uint32_t first, second;  // halfedges
    std::uint64_t patches;        // the two faces' patches, as one key
    std::uint32_t votes = 0;
  };
  std::vector<Pairing> pairings;  // per split edge, its candidate pairs: split_start[i] .. split_start[i+1]
  std::vector<std::uint32_t> split_start{0};
  struct Page {
    std::uint32_t halfedge;
    bool forward;    // runs from the edge's smaller vertex to its larger
    Vec3 direction;  // from the edge towards the face's far corner, across the edge's axis
  };
  std::vector<Page> pages;
  // Patches: faces joined across two-face edges.
  UnionFind patches(static_cast<std::uint32_t>(triangles_.size()));
  for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
    if (edges_.face_count(e) == 2) patches.unite(edges_.halfedges[edges_.offsets[e]] / 3, edges_.halfedges[edges_.offsets[e] + 1] / 3);
  }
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
        if (opening < M_PI / 2) continue;
        const std::uint64_t p = patches.find(pages[i].halfedge / 3), q = patches.find(pages[j].halfedge / 3);
        pairings.push_back({M_PI - opening, pages[i].halfedge, pages[j].halfedge, std::min(p, q) << 32 | std::max(p, q)});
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
      if (sheet_twin_[pairing.first] != no_index || sheet_twin_[pairing.second] != no_index) continue;
      sheet_twin_[pairing.first] = pairing.second;
      sheet_twin_[pairing.second] = pairing.first;
      take(pairing);
    }
  };
  auto flattest = [](const Pairing& a, const Pairing& b) {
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
  std::fill(sheet_twin_.begin(), sheet_twin_.end(), no_index);
  for (std::size_t edge = 0; edge < split_edges.size(); ++edge) {
    pair_greedily(
        edge,
        [&](const Pairing& a, const Pairing& b) { return a.votes != b.votes ? a.votes > b.votes : flattest(a, b); },
        [](const Pairing&) {});
  }
  drop_unsound_sheets(split_edges);
  std::uint64_t detached_faces = 0;
  for (std::uint32_t e : split_edges) {
    for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) detached_faces += sheet_twin_[edges_.halfedges[i]] == no_index;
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

void Intake::build_topology() {
  TriMesh& topology = mesh_.topology;
  // Exact edge count: every sheet on a split edge gets an edge of its own there.
  std::size_t edge_count = 0;
  for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
    if (edges_.face_count(e) <= 2) {
      ++edge_count;
      continue;
    }
    for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) {
      const std::uint32_t h = edges_.halfedges[i];
      if (sheet_twin_[h] == no_index || sheet_twin_[h] > h) ++edge_count;
    }
  }
  topology.reserve(mesh_.source_vertex.size(), edge_count, triangles_.size());
  for (std::uint32_t source : mesh_.source_vertex) {
    const Vec3& p = position(source);
    topology.add_vertex(TriMesh::Point(p[0], p[1], p[2]));
  }
  mesh_.source_face = std::move(triangle_source_);
  mesh_.face_component = std::move(triangle_component_);
  for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
    std::array<OpenMesh::VertexHandle, 3> corners;
    for (std::uint32_t k = 0; k < 3; ++k) corners[k] = OpenMesh::VertexHandle(static_cast<int>(corner_vertex_[3 * t + k]));
    if (flipped_[t]) std::swap(corners[1], corners[2]);
    if (!topology.add_face(corners[0], corners[1], corners[2]).is_valid()) {
      // Every earlier step exists to make this impossible.
      throw std::logic_error("internal error: OpenMesh refused cleaned face " + std::to_string(t));
    }
  }
}

}  // namespace flatcut::intake_steps
