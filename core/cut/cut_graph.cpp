#include "core/cut/cut_graph.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>

#include "core/cut/mirror_symmetry.h"
#include "core/cut/seam_path.h"
#include "core/mesh/union_find.h"

namespace flatcut {

const char* to_string(SeamReason reason) {
  switch (reason) {
    case SeamReason::curvature: return "curvature";
    case SeamReason::closed_seed: return "closed_seed";
    case SeamReason::loop_join: return "loop_join";
    case SeamReason::handle: return "handle";
    case SeamReason::flip: return "flip";
    case SeamReason::overlap: return "overlap";
    case SeamReason::strain: return "strain";
    case SeamReason::user: return "user";
    case SeamReason::file: return "file";
  }
  return "unknown";
}

std::optional<SeamReason> parse_seam_reason(std::string_view name) {
  for (SeamReason reason : {SeamReason::curvature, SeamReason::closed_seed, SeamReason::loop_join, SeamReason::handle,
                            SeamReason::flip, SeamReason::overlap, SeamReason::strain, SeamReason::user, SeamReason::file}) {
    if (name == to_string(reason)) return reason;
  }
  return std::nullopt;
}

namespace {

// The edge a seam steps along; a step that is not an edge is a bug of the seam's maker.
std::uint32_t seam_edge_between(const MeshGraph& graph, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t edge = graph.edge_between(a, b);
  if (edge != no_edge) return edge;
  throw std::logic_error("cut graph: vertices " + std::to_string(a) + " and " + std::to_string(b) + " share no edge");
}

// CutOptions::max_candidate_share takes effect only past this many candidates: a coarse polyhedron's
// corners are few, whatever their share of its vertices (the cube's 4 of 8), and they are cut.
constexpr std::size_t spread_candidates_floor = 32;

class CutBuilder {
 public:
  CutBuilder(const MeshGraph& graph, std::span<const double> kappa, const CutOptions& options, std::span<const PlacedSeam> given,
             std::vector<bool> forbidden, const MeshMirror* mirror)
      : graph_(graph), kappa_(kappa), options_(options), given_(given), mirror_(mirror) {
    result_.seam_edge.assign(graph.edge_count(), false);
    result_.forbidden = std::move(forbidden);
    on_cut_.assign(graph.vertex_count(), false);
    for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
      if (graph.boundary_vertex[v]) add_to_cut(v);
    }
    if (mirror_ != nullptr) {
      component_image_.assign(graph.component_count(), UINT32_MAX);
      for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
        component_image_[graph.vertex_component[v]] = graph.vertex_component[mirror_->vertex[v]];
      }
    }
  }

  CutGraph run() {
    add_given_seams();
    seed_closed_components();
    join_boundary_loops();
    if (options_.curvature_cuts) {
      cut_through_candidates();
    } else {
      find_candidates();
    }
    extend_lone_seed_edges();
    cut_handles();
    if (mirror_ != nullptr) make_symmetric();
    count_forbidden_crossings();
    return std::move(result_);
  }

 private:
  bool forbidden(std::uint32_t v) const { return !result_.forbidden.empty() && result_.forbidden[v]; }

  // With a mirror: whether the cuts of component c are made there, not as the images of its mirror
  // component's (the lower-numbered of two makes them; a component that is its own image, itself).
  bool component_leads(std::size_t c) const { return mirror_ == nullptr || component_image_[c] >= c; }

  // With a mirror: whether a cut chosen from `v` is made, not left to its image's: in a leading
  // component, and in one that is its own image on the plane or on the normal's side.
  bool leads(std::uint32_t v) const {
    if (mirror_ == nullptr) return true;
    const std::uint32_t c = graph_.vertex_component[v];
    if (component_image_[c] != c) return component_image_[c] > c;
    return mirror_->vertex[v] == v || mirror_->signed_distance(graph_.positions[v]) > 0.0;
  }

  // The images of the seams from `first` on, added; their vertices join the cut. Returns how many.
  std::size_t add_images(std::size_t first) {
    const std::size_t before = result_.seams.size();
    const std::size_t added = add_mirror_images(graph_, *mirror_, result_, first);
    for (std::size_t s = before; s < result_.seams.size(); ++s) {
      for (std::uint32_t v : result_.seams[s].vertices) add_to_cut(v);
    }
    return added;
  }

  // The cut made its own mirror image: the images of all seams added, then the parts of the cut they
  // leave apart in a component joined (an image of a closed piece's seed in another component, say)
  // and any handle left open cut, until the images add nothing. An image runs from the cut to the
  // cut, so it splits a disk into disks; the passes end when the joins and handles are their own
  // images.
  void make_symmetric() {
    constexpr int passes = 8;
    for (int pass = 0; pass < passes && add_images(0) > 0; ++pass) {
      std::vector<std::vector<std::uint32_t>> parts;
      std::vector<std::int64_t> part_of;
      std::vector<std::uint32_t> part_component;
      find_cut_parts(parts, part_of, part_component);
      join_parts(parts, part_of, part_component);
      cut_handles();
    }
  }

  // The connected parts of the cut (boundary loops and seams joined where they touch), as
  // join_parts() takes them.
  void find_cut_parts(std::vector<std::vector<std::uint32_t>>& parts, std::vector<std::int64_t>& part_of,
                      std::vector<std::uint32_t>& part_component) const {
    UnionFind joined(static_cast<std::uint32_t>(graph_.vertex_count()));
    for (std::uint32_t e = 0; e < graph_.edge_count(); ++e) {
      if (result_.seam_edge[e] || graph_.boundary_edge[e]) joined.unite(graph_.edges[e][0], graph_.edges[e][1]);
    }
    part_of.assign(graph_.vertex_count(), -1);
    std::vector<std::int64_t> part_of_root(graph_.vertex_count(), -1);
    for (std::uint32_t v : cut_vertices_) {
      std::int64_t& part = part_of_root[joined.find(v)];
      if (part < 0) {
        part = static_cast<std::int64_t>(parts.size());
        parts.emplace_back();
        part_component.push_back(graph_.vertex_component[v]);
      }
      parts[static_cast<std::size_t>(part)].push_back(v);
      part_of[v] = part;
    }
  }

  // The shortest edge of `v` to seed a closed piece with, to a neighbour not forbidden when
  // `outside_forbidden`; with a mirror, only an edge that is its own image (so that the seed is), none
  // if there is no such edge. UINT32_MAX if there is none.
  std::uint32_t seed_partner(std::uint32_t v, bool outside_forbidden) const {
    if (mirror_ == nullptr) return closest_neighbour(v, outside_forbidden);
    const auto neighbours = graph_.neighbours(v);
    const auto edges = graph_.neighbour_edges(v);
    std::uint32_t best = UINT32_MAX;
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      if ((outside_forbidden && forbidden(neighbours[i])) || mirror_->edge[edges[i]] != edges[i]) continue;
      if (best == UINT32_MAX || graph_.edge_length[edges[i]] < graph_.edge_length[edges[best]]) best = static_cast<std::uint32_t>(i);
    }
    return best == UINT32_MAX ? UINT32_MAX : neighbours[best];
  }

  DistanceMap outside_forbidden(DistanceMapMethod method) const { return DistanceMap(graph_, method, result_.forbidden); }

  // The cuts that make disks and pass through the forbidden region: where it parts what they must join
  // (a boundary loop inside it, a handle it wraps), or covers a closed piece.
  void count_forbidden_crossings() {
    if (result_.forbidden.empty()) return;
    for (const Seam& seam : result_.seams) {
      if (seam.reason == SeamReason::user || seam.reason == SeamReason::file) continue;
      if (std::any_of(seam.vertices.begin(), seam.vertices.end(), [&](std::uint32_t v) { return forbidden(v); })) {
        ++result_.forbidden_crossings;
      }
    }
  }

  void add_to_cut(std::uint32_t v) {
    if (!on_cut_[v]) cut_vertices_.push_back(v);
    on_cut_[v] = true;
  }

  void add_seam(Seam seam) {
    for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) {
      result_.seam_edge[seam_edge_between(graph_, seam.vertices[i], seam.vertices[i + 1])] = true;
    }
    for (std::uint32_t v : seam.vertices) add_to_cut(v);
    result_.seams.push_back(std::move(seam));
  }

  void add_given_seams() {
    for (const PlacedSeam& placed : given_) {
      for (std::size_t i = 0; i + 1 < placed.vertices.size(); ++i) {
        const std::uint32_t edge = seam_edge_between(graph_, placed.vertices[i], placed.vertices[i + 1]);
        if (!graph_.boundary_edge[edge]) result_.seam_edge[edge] = true;
      }
      for (std::uint32_t v : placed.vertices) add_to_cut(v);
      result_.seams.push_back({placed.vertices, placed.from_file ? SeamReason::file : SeamReason::user, placed.vertices[0], 0.0});
    }
  }

  // Section 4.4, closed surfaces: the initial cut edge e_init is the shortest edge at the vertex of
  // largest kappa (after Gu et al.'s geometry images). A closed piece with a given seam is cut already.
  // Outside the forbidden region: its vertex of largest kappa there, the shortest edge to a neighbour
  // there (the whole piece forbidden: as if nothing were).
  void seed_closed_components() {
    const std::size_t components = graph_.component_count();
    std::vector<bool> has_boundary(components, false);
    std::vector<std::uint32_t> apex(components, UINT32_MAX);
    std::vector<bool> apex_allowed(components, false);
    for (std::uint32_t v = 0; v < graph_.vertex_count(); ++v) {
      const std::uint32_t c = graph_.vertex_component[v];
      if (on_cut_[v]) has_boundary[c] = true;
      const bool allowed = !forbidden(v) && seed_partner(v, !result_.forbidden.empty()) != UINT32_MAX;
      if (apex[c] == UINT32_MAX || (allowed && !apex_allowed[c]) || (allowed == apex_allowed[c] && kappa_[v] > kappa_[apex[c]])) {
        apex[c] = v;
        apex_allowed[c] = allowed;
      }
    }
    for (std::size_t c = 0; c < components; ++c) {
      if (has_boundary[c] || apex[c] == UINT32_MAX || !component_leads(c)) continue;
      const std::uint32_t v = apex[c];
      std::uint32_t partner = seed_partner(v, apex_allowed[c] && !result_.forbidden.empty());
      if (partner == UINT32_MAX) partner = closest_neighbour(v, apex_allowed[c]);
      add_seam({{v, partner}, SeamReason::closed_seed, v, kappa_[v]});
    }
  }

  // The neighbour of `v` across its shortest edge, but not `other`; with `outside_forbidden`, the
  // closest one not forbidden. UINT32_MAX if there is none.
  std::uint32_t closest_neighbour(std::uint32_t v, bool outside_forbidden, std::uint32_t other = UINT32_MAX) const {
    const auto neighbours = graph_.neighbours(v);
    const auto edges = graph_.neighbour_edges(v);
    std::size_t shortest = neighbours.size();
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      if (neighbours[i] == other || (outside_forbidden && forbidden(neighbours[i]))) continue;
      if (shortest == neighbours.size() || graph_.edge_length[edges[i]] < graph_.edge_length[edges[shortest]]) shortest = i;
    }
    return shortest == neighbours.size() ? UINT32_MAX : neighbours[shortest];
  }

  // Section 4.4, several boundary loops: the loops, each with the given seams that touch it, joined
  // by join_parts().
  void join_boundary_loops() {
    std::vector<std::int64_t> loop_of(graph_.vertex_count(), -1);
    std::vector<std::vector<std::uint32_t>> loops;
    std::vector<std::uint32_t> loop_component;
    for (std::uint32_t start = 0; start < graph_.vertex_count(); ++start) {
      if (!graph_.boundary_vertex[start] || loop_of[start] >= 0) continue;
      const auto id = static_cast<std::int64_t>(loops.size());
      loops.emplace_back();
      loop_component.push_back(graph_.vertex_component[start]);
      // Walk the loop: the intake left every boundary vertex with exactly two boundary edges.
      for (std::uint32_t at = start; at != UINT32_MAX;) {
        loop_of[at] = id;
        loops.back().push_back(at);
        std::uint32_t next = UINT32_MAX;
        const auto neighbours = graph_.neighbours(at);
        const auto edges = graph_.neighbour_edges(at);
        for (std::size_t i = 0; i < neighbours.size(); ++i) {
          if (graph_.boundary_edge[edges[i]] && loop_of[neighbours[i]] < 0) {
            next = neighbours[i];
            break;
          }
        }
        at = next;
      }
    }
    group_with_given_seams(loops, loop_of, loop_component);
    join_parts(loops, loop_of, loop_component);
  }

  // Joins the parts of the cut (`loops`, `loop_of` each vertex's part or -1, `loop_component` each
  // part's component) in each component: the map B' has only the parts joined so far as seeds; the
  // vertex of another part with the smallest weight starts the shortest cut to them. With a mirror,
  // a component that follows its image is left to the image's joins.
  void join_parts(const std::vector<std::vector<std::uint32_t>>& loops, const std::vector<std::int64_t>& loop_of,
                  const std::vector<std::uint32_t>& loop_component) {
    for (std::size_t c = 0; c < graph_.component_count(); ++c) {
      if (!component_leads(c)) continue;
      std::vector<std::size_t> in_component;
      for (std::size_t l = 0; l < loops.size(); ++l) {
        if (loop_component[l] == c) in_component.push_back(l);
      }
      if (in_component.size() < 2) continue;
      std::vector<bool> joined(loops.size(), false);
      joined[in_component[0]] = true;
      DistanceMap map = outside_forbidden(options_.map);
      map.reset(loops[in_component[0]]);
      std::vector<std::uint32_t> joined_vertices = loops[in_component[0]];  // the seeds, for a map through the region
      for (std::size_t round = 1; round < in_component.size(); ++round) {
        const auto closest_on_unjoined = [&](const DistanceMap& by) {
          std::uint32_t closest = UINT32_MAX;
          for (std::size_t l : in_component) {
            if (joined[l]) continue;
            for (std::uint32_t v : loops[l]) {
              if (closest == UINT32_MAX || by[v] < by[closest]) closest = v;
            }
          }
          return closest;
        };
        std::uint32_t closest = closest_on_unjoined(map);
        SeamPath path;
        if (std::isfinite(map[closest])) {
          path = descend_to_seeds(graph_, map, closest);
        } else {  // the forbidden region parts the loops left from those joined: the join crosses it
          DistanceMap through(graph_, options_.map);
          through.reset(joined_vertices);
          closest = closest_on_unjoined(through);
          path = descend_to_seeds(graph_, through, closest);
        }
        result_.descent_fallbacks += path.used_exact_fallback ? 1 : 0;
        const auto loop = static_cast<std::size_t>(loop_of[closest]);
        joined[loop] = true;
        map.add_seeds(path.vertices);
        map.add_seeds(loops[loop]);
        joined_vertices.insert(joined_vertices.end(), path.vertices.begin(), path.vertices.end());
        joined_vertices.insert(joined_vertices.end(), loops[loop].begin(), loops[loop].end());
        add_seam({std::move(path.vertices), SeamReason::loop_join, closest, 0.0});
      }
    }
  }

  // A given seam is one more part of the cut to join, as a loop is; a seam that touches a loop (or
  // another seam) is one part with it. Rewrites `loops` as those parts, the loops first in their order,
  // and `loop_of` and `loop_component` to match; without given seams they stay as they are.
  void group_with_given_seams(std::vector<std::vector<std::uint32_t>>& loops, std::vector<std::int64_t>& loop_of,
                              std::vector<std::uint32_t>& loop_component) const {
    if (given_.empty()) return;
    const std::size_t loop_count = loops.size();
    UnionFind parts(static_cast<std::uint32_t>(loop_count + given_.size()));
    std::vector<std::int64_t> part_at(graph_.vertex_count(), -1);  // a loop's or seam's item per vertex
    for (std::uint32_t v = 0; v < graph_.vertex_count(); ++v) part_at[v] = loop_of[v];
    for (std::size_t s = 0; s < given_.size(); ++s) {
      const auto item = static_cast<std::uint32_t>(loop_count + s);
      for (std::uint32_t v : given_[s].vertices) {
        if (part_at[v] >= 0) {
          parts.unite(item, static_cast<std::uint32_t>(part_at[v]));
        } else {
          part_at[v] = item;
        }
      }
    }
    std::vector<std::int64_t> group_of_root(loop_count + given_.size(), -1);
    std::vector<std::vector<std::uint32_t>> groups;
    std::vector<std::uint32_t> group_component;
    const auto group_of = [&](std::uint32_t item) {
      const std::uint32_t root = parts.find(item);
      if (group_of_root[root] < 0) {
        group_of_root[root] = static_cast<std::int64_t>(groups.size());
        groups.emplace_back();
        group_component.push_back(item < loop_count ? loop_component[item] : graph_.vertex_component[given_[item - loop_count].vertices[0]]);
      }
      return static_cast<std::size_t>(group_of_root[root]);
    };
    for (std::size_t item = 0; item < loop_count + given_.size(); ++item) {
      const std::size_t group = group_of(static_cast<std::uint32_t>(item));
      const auto& vertices = item < loop_count ? loops[item] : given_[item - loop_count].vertices;
      for (std::uint32_t v : vertices) {
        if (loop_of[v] < 0 || item < loop_count) groups[group].push_back(v);
      }
    }
    for (std::uint32_t v = 0; v < graph_.vertex_count(); ++v) {
      loop_of[v] = part_at[v] < 0 ? -1 : static_cast<std::int64_t>(group_of(static_cast<std::uint32_t>(part_at[v])));
    }
    loops = std::move(groups);
    loop_component = std::move(group_component);
  }

  // Section 4.2, DetermineCuttingPathReducingStretch: candidates in a min-heap by their weight; each path
  // joins the cut and the map is updated before the next candidate is taken.
  void find_candidates() {
    for (std::uint32_t v = 0; v < graph_.vertex_count(); ++v) {
      if (!graph_.boundary_vertex[v]) result_.kappa_max = std::max(result_.kappa_max, kappa_[v]);
    }
    result_.epsilon = options_.epsilon ? *options_.epsilon : options_.epsilon_ratio * result_.kappa_max;
    // Only positive curvature is cut: where kappa_max is negative (a saddle) the ratio would otherwise
    // select the least negative vertices.
    for (std::uint32_t v = 0; v < graph_.vertex_count(); ++v) {
      if (!graph_.boundary_vertex[v] && kappa_[v] > result_.epsilon && kappa_[v] > 0.0 && !forbidden(v)) {
        result_.candidates.push_back(v);
      }
    }
  }

  void cut_through_candidates() {
    find_candidates();
    if (result_.candidates.empty()) return;
    if (options_.max_candidate_share) {
      const auto interior = static_cast<double>(std::count(graph_.boundary_vertex.begin(), graph_.boundary_vertex.end(), false));
      const std::size_t count = result_.candidates.size();
      result_.curvature_spread = count > spread_candidates_floor && static_cast<double>(count) > *options_.max_candidate_share * interior;
      if (result_.curvature_spread) return;
    }
    DistanceMap map = outside_forbidden(options_.map);
    const auto start = std::chrono::steady_clock::now();
    map.reset(cut_vertices_);
    result_.map_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    using Entry = std::pair<double, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
    for (std::uint32_t v : result_.candidates) {
      if (leads(v)) heap.emplace(map[v], v);  // with a mirror, the other side's are cut as images
    }
    while (!heap.empty()) {
      const auto [weight, v] = heap.top();
      heap.pop();
      if (map.is_seed(v) || !std::isfinite(weight)) continue;  // an earlier path passes through it, or only the forbidden region reaches it
      if (weight != map[v]) {       // lowered by an earlier path: re-queue at its current weight
        heap.emplace(map[v], v);
        continue;
      }
      SeamPath path = descend_to_seeds(graph_, map, v);
      result_.descent_fallbacks += path.used_exact_fallback ? 1 : 0;
      map.add_seeds(path.vertices);
      add_seam({std::move(path.vertices), SeamReason::curvature, v, kappa_[v]});
      if (mirror_ != nullptr) {
        const std::size_t image = result_.seams.size();
        add_images(image - 1);
        for (std::size_t k = image; k < result_.seams.size(); ++k) map.add_seeds(result_.seams[k].vertices);
      }
    }
  }

  // A closed piece whose only cut is its initial edge would stay closed: the two sides of one edge share
  // both ends, and opening needs a vertex between them. The seed grows by the shortest edge at its far
  // end, so that the cut is a path of two edges and opens to a disk.
  void extend_lone_seed_edges() {
    std::vector<std::size_t> cuts_in_component(graph_.component_count(), 0);
    for (const Seam& seam : result_.seams) ++cuts_in_component[graph_.vertex_component[seam.vertices[0]]];
    std::vector<bool> has_boundary(graph_.component_count(), false);
    for (std::uint32_t v = 0; v < graph_.vertex_count(); ++v) {
      if (graph_.boundary_vertex[v]) has_boundary[graph_.vertex_component[v]] = true;
    }
    for (Seam& seam : result_.seams) {
      const std::uint32_t component = graph_.vertex_component[seam.vertices[0]];
      const bool given = seam.reason == SeamReason::user || seam.reason == SeamReason::file;
      const bool lone_edge = seam.reason == SeamReason::closed_seed || (given && along_one_edge(seam.vertices));
      if (!lone_edge || has_boundary[component] || cuts_in_component[component] != 1) continue;
      seam.vertices.resize(2);  // a given a-b-a is the edge a-b
      const std::uint32_t far_end = seam.vertices[1];
      std::uint32_t next = closest_neighbour(far_end, true, seam.vertices[0]);
      if (next == UINT32_MAX) next = closest_neighbour(far_end, false, seam.vertices[0]);
      seam.vertices.push_back(next);
      result_.seam_edge[graph_.edge_between(far_end, next)] = true;
      add_to_cut(next);
    }
  }

  // A path that steps along one edge only (a-b, or a-b-a as a closed given path may), which opens nothing.
  static bool along_one_edge(const std::vector<std::uint32_t>& path) {
    const auto edge = [&](std::size_t i) { return std::pair(std::min(path[i], path[i + 1]), std::max(path[i], path[i + 1])); };
    for (std::size_t i = 1; i + 1 < path.size(); ++i) {
      if (edge(i) != edge(0)) return false;
    }
    return true;
  }

  // Handles, which the paper does not treat: a greedy tree-cotree decomposition (Erickson and
  // Whittlesey 2005) rooted at the whole cut. T is the shortest-path tree to the cut, T* a maximum
  // spanning tree of the dual edges that neither cross the cut nor lie in T, weighted by the length of
  // the loop each edge closes; each edge left over closes one of the 2g shortest loops that, cut open,
  // leave a disk.
  //
  // With a forbidden region, T is the shortest-path tree outside it, and a vertex it leaves out (in the
  // region, or reached only through it) hangs on the shortest-path tree through it; a loop through the
  // region counts as infinitely long, so that T* takes its dual edge first and the loops cut keep out of
  // the region where the topology lets them.
  void cut_handles() {
    const bool any_handle = std::any_of(graph_.component_genus.begin(), graph_.component_genus.end(),
                                        [](std::int64_t genus) { return genus > 0; });
    if (!any_handle) return;
    DistanceMap map = outside_forbidden(DistanceMapMethod::exact);
    map.reset(cut_vertices_);
    std::optional<DistanceMap> through;  // the tree's map for what `map` leaves out
    if (!result_.forbidden.empty()) {
      through.emplace(graph_, DistanceMapMethod::exact);
      through->reset(cut_vertices_);
    }
    const std::size_t vertex_count = graph_.vertex_count();
    std::vector<std::uint32_t> parent(vertex_count, UINT32_MAX);
    std::vector<bool> tree_edge(graph_.edge_count(), false);
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
      const DistanceMap& by = std::isfinite(map[v]) || !through ? map : *through;
      if (by.is_seed(v)) continue;
      const auto neighbours = graph_.neighbours(v);
      const auto edges = graph_.neighbour_edges(v);
      std::size_t best = 0;
      for (std::size_t i = 1; i < neighbours.size(); ++i) {
        if (by[neighbours[i]] + graph_.edge_length[edges[i]] < by[neighbours[best]] + graph_.edge_length[edges[best]]) best = i;
      }
      parent[v] = neighbours[best];
      tree_edge[edges[best]] = true;
    }
    std::vector<std::uint32_t> dual_edges;
    for (std::uint32_t e = 0; e < graph_.edge_count(); ++e) {
      if (!graph_.boundary_edge[e] && !result_.seam_edge[e] && !tree_edge[e]) dual_edges.push_back(e);
    }
    auto loop_length = [&](std::uint32_t e) {
      return map[graph_.edges[e][0]] + map[graph_.edges[e][1]] + graph_.edge_length[e];
    };
    std::stable_sort(dual_edges.begin(), dual_edges.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return loop_length(a) > loop_length(b); });
    UnionFind faces(static_cast<std::uint32_t>(graph_.face_count()));
    std::vector<std::uint32_t> leftover;
    for (std::uint32_t e : dual_edges) {
      if (!faces.unite(graph_.edge_faces[e][0], graph_.edge_faces[e][1])) leftover.push_back(e);
    }
    // Shortest loops first, so that a later loop can reuse the seams of an earlier one.
    std::reverse(leftover.begin(), leftover.end());
    for (std::uint32_t e : leftover) {
      std::vector<std::uint32_t> vertices;
      for (std::uint32_t at = graph_.edges[e][0]; at != UINT32_MAX; at = parent[at]) vertices.push_back(at);
      std::reverse(vertices.begin(), vertices.end());
      for (std::uint32_t at = graph_.edges[e][1]; at != UINT32_MAX; at = parent[at]) vertices.push_back(at);
      add_seam({std::move(vertices), SeamReason::handle, graph_.edges[e][0], 0.0});
    }
  }

  const MeshGraph& graph_;
  std::span<const double> kappa_;
  const CutOptions& options_;
  std::span<const PlacedSeam> given_;
  const MeshMirror* mirror_;
  std::vector<std::uint32_t> component_image_;  // with a mirror: per component, its mirror image's
  CutGraph result_;
  std::vector<bool> on_cut_;                 // boundary and seam vertices
  std::vector<std::uint32_t> cut_vertices_;  // the same, as a list
};

}  // namespace

std::vector<std::uint32_t> cut_vertices(const MeshGraph& graph, const CutGraph& cut) {
  std::vector<bool> on_cut(graph.boundary_vertex);
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    if (cut.seam_edge[e]) on_cut[graph.edges[e][0]] = on_cut[graph.edges[e][1]] = true;
  }
  std::vector<std::uint32_t> vertices;
  for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
    if (on_cut[v]) vertices.push_back(v);
  }
  return vertices;
}

void add_descended_seam(const MeshGraph& graph, CutGraph& cut, SeamPath path, SeamReason reason, std::uint32_t source) {
  cut.descent_fallbacks += path.used_exact_fallback ? 1 : 0;
  for (std::size_t i = 0; i + 1 < path.vertices.size(); ++i) {
    cut.seam_edge[seam_edge_between(graph, path.vertices[i], path.vertices[i + 1])] = true;
  }
  cut.seams.push_back({std::move(path.vertices), reason, source, 0.0});
}

bool add_cut_from_farthest(const MeshGraph& graph, CutGraph& cut, std::span<const std::uint32_t> vertices,
                          DistanceMapMethod method) {
  const DistanceMap map = map_outside_forbidden(graph, cut, method, cut_vertices(graph, cut));
  // The paper's step 3 starts from the vertex of smallest map value; from a large folded region that
  // cut only nicks its near edge and the fold stays; from the farthest vertex the cut runs through the
  // fold (docs/decisions.md, "flip cuts from the farthest vertex").
  std::uint32_t start = UINT32_MAX;
  for (std::uint32_t v : vertices) {
    if (map.is_seed(v) || !std::isfinite(map[v])) continue;
    if (start == UINT32_MAX || map[v] > map[start] || (map[v] == map[start] && v < start)) start = v;
  }
  if (start == UINT32_MAX) return false;
  add_descended_seam(graph, cut, descend_to_seeds(graph, map, start), SeamReason::flip, start);
  return true;
}

CutGraph find_cut_graph(const MeshGraph& graph, std::span<const double> kappa, const CutOptions& options,
                        std::span<const PlacedSeam> given, std::vector<bool> forbidden, const MeshMirror* mirror) {
  return CutBuilder(graph, kappa, options, given, std::move(forbidden), mirror).run();
}

DistanceMap map_outside_forbidden(const MeshGraph& graph, const CutGraph& cut, DistanceMapMethod method,
                                  std::span<const std::uint32_t> seeds) {
  DistanceMap map(graph, method, cut.forbidden);
  map.reset(seeds);
  return map;
}

}  // namespace flatcut
