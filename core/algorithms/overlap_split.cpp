#include "core/algorithms/overlap_split.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "core/mesh/vector_math.h"

namespace flatcut {
namespace {

using Triangle = std::array<Vec2, 3>;

// A split must leave both parts at least this many faces, and a hundredth of the piece: the smallest
// overlaps (a seam's two sides pressed over each other near its end) would otherwise be cut off as
// crumbs of one to nine triangles (the t-shirt came out in 25 pieces, 19 of them such crumbs).
constexpr std::size_t smallest_part = 32;

// Pairs of overlapping regions tried per piece and layout.
constexpr int max_attempts_per_piece = 4;

// Whether an edge of t (counter-clockwise) has all of u on its outer side, up to a billionth of its
// length: faces that only touch (the two sides of a seam that has not opened) do not overlap.
bool separated_by_an_edge_of(const Triangle& t, const Triangle& u) {
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2& p = t[k];
    const Vec2& q = t[(k + 1) % 3];
    const double ex = q[0] - p[0], ey = q[1] - p[1];
    const double tolerance = 1e-9 * (ex * ex + ey * ey);
    bool all_outside = true;
    for (const Vec2& r : u) {
      if (ex * (r[1] - p[1]) - ey * (r[0] - p[0]) > tolerance) {
        all_outside = false;
        break;
      }
    }
    if (all_outside) return true;
  }
  return false;
}

// Two triangles overlap unless an edge of one separates them (the separating axis theorem).
bool triangles_overlap(const Triangle& t, const Triangle& u) {
  return !separated_by_an_edge_of(t, u) && !separated_by_an_edge_of(u, t);
}

// The pairs (f, g), f < g, of faces of one piece that share no vertex and overlap, in order, found
// through a uniform grid of cells the size of the mean 2D edge; a pair is tested in the first cell
// both faces' bounding boxes cover.
std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_pairs(const OpenedMesh& opened, std::span<const Vec2> uv) {
  const std::size_t face_count = opened.faces.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (face_count < 2) return pairs;
  double length_sum = 0.0;
  for (const auto& c : opened.faces) length_sum += distance(uv[c[0]], uv[c[1]]) + distance(uv[c[1]], uv[c[2]]) + distance(uv[c[2]], uv[c[0]]);
  if (!(length_sum > 0)) return pairs;
  const double cell = length_sum / static_cast<double>(3 * face_count);
  const auto cell_of = [cell](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
  const auto key = [](std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ (static_cast<std::uint64_t>(y) & 0xffffffffu);
  };
  struct Box {
    std::int64_t x0, y0, x1, y1;
  };
  std::vector<Box> boxes(face_count);
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  for (std::uint32_t f = 0; f < face_count; ++f) {
    const auto& c = opened.faces[f];
    const auto [x_low, x_high] = std::minmax({uv[c[0]][0], uv[c[1]][0], uv[c[2]][0]});
    const auto [y_low, y_high] = std::minmax({uv[c[0]][1], uv[c[1]][1], uv[c[2]][1]});
    boxes[f] = {cell_of(x_low), cell_of(y_low), cell_of(x_high), cell_of(y_high)};
    for (std::int64_t x = boxes[f].x0; x <= boxes[f].x1; ++x) {
      for (std::int64_t y = boxes[f].y0; y <= boxes[f].y1; ++y) cells[key(x, y)].push_back(f);
    }
  }
  const auto triangle = [&](std::uint32_t f) {
    const auto& c = opened.faces[f];
    return Triangle{uv[c[0]], uv[c[1]], uv[c[2]]};
  };
  for (const auto& [where, members] : cells) {
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::uint32_t f = members[i];
      for (std::size_t j = i + 1; j < members.size(); ++j) {
        const std::uint32_t g = members[j];
        if (opened.piece[f] != opened.piece[g]) continue;
        if (key(std::max(boxes[f].x0, boxes[g].x0), std::max(boxes[f].y0, boxes[g].y0)) != where) continue;
        const auto& a = opened.faces[f];
        const auto& b = opened.faces[g];
        if (std::any_of(a.begin(), a.end(), [&](std::uint32_t v) { return v == b[0] || v == b[1] || v == b[2]; })) continue;
        if (triangles_overlap(triangle(f), triangle(g))) pairs.emplace_back(std::min(f, g), std::max(f, g));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Maximum flow by Dinic's algorithm on an undirected graph (each edge its capacity both ways).
class MaxFlow {
 public:
  explicit MaxFlow(std::size_t nodes) : first_(nodes, -1), level_(nodes), next_arc_(nodes) {}

  void add_edge(std::uint32_t a, std::uint32_t b, double capacity) {
    arcs_.push_back({b, capacity, first_[a]});
    first_[a] = static_cast<std::int64_t>(arcs_.size() - 1);
    arcs_.push_back({a, capacity, first_[b]});
    first_[b] = static_cast<std::int64_t>(arcs_.size() - 1);
  }

  // Arcs with no more than `negligible` capacity left count as full (rounding would otherwise leave
  // slivers of capacity to push through, step after step).
  void run(std::uint32_t source, std::uint32_t sink, double negligible) {
    negligible_ = negligible;
    while (levels_from(source, sink)) {
      for (std::size_t v = 0; v < first_.size(); ++v) next_arc_[v] = first_[v];
      while (push(source, sink, std::numeric_limits<double>::infinity()) > negligible_) {
      }
    }
  }

  // After run(): the nodes the source still reaches through arcs with capacity left (its side of a
  // minimum cut).
  std::vector<bool> source_side(std::uint32_t source) const {
    std::vector<bool> reached(first_.size(), false);
    std::vector<std::uint32_t> stack = {source};
    reached[source] = true;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (std::int64_t a = first_[v]; a >= 0; a = arcs_[static_cast<std::size_t>(a)].next) {
        const Arc& arc = arcs_[static_cast<std::size_t>(a)];
        if (arc.capacity > negligible_ && !reached[arc.to]) reached[arc.to] = true, stack.push_back(arc.to);
      }
    }
    return reached;
  }

 private:
  struct Arc {
    std::uint32_t to;
    double capacity;  // left
    std::int64_t next;
  };

  bool levels_from(std::uint32_t source, std::uint32_t sink) {
    std::fill(level_.begin(), level_.end(), -1);
    std::queue<std::uint32_t> queue;
    level_[source] = 0;
    queue.push(source);
    while (!queue.empty()) {
      const std::uint32_t v = queue.front();
      queue.pop();
      for (std::int64_t a = first_[v]; a >= 0; a = arcs_[static_cast<std::size_t>(a)].next) {
        const Arc& arc = arcs_[static_cast<std::size_t>(a)];
        if (arc.capacity > negligible_ && level_[arc.to] < 0) level_[arc.to] = level_[v] + 1, queue.push(arc.to);
      }
    }
    return level_[sink] >= 0;
  }

  double push(std::uint32_t v, std::uint32_t sink, double limit) {
    if (v == sink) return limit;
    for (std::int64_t& a = next_arc_[v]; a >= 0; a = arcs_[static_cast<std::size_t>(a)].next) {
      Arc& arc = arcs_[static_cast<std::size_t>(a)];
      if (arc.capacity <= negligible_ || level_[arc.to] != level_[v] + 1) continue;
      const double pushed = push(arc.to, sink, std::min(limit, arc.capacity));
      if (pushed > negligible_) {
        arc.capacity -= pushed;
        arcs_[static_cast<std::size_t>(a ^ 1)].capacity += pushed;  // arcs come in pairs
        return pushed;
      }
    }
    return 0.0;
  }

  std::vector<std::int64_t> first_;
  std::vector<Arc> arcs_;
  std::vector<int> level_;
  std::vector<std::int64_t> next_arc_;
  double negligible_ = 0.0;
};

class PieceSplitter {
 public:
  PieceSplitter(const MeshGraph& graph, CutGraph& cut, const std::vector<bool>& overlapping) : graph_(graph), cut_(cut) {
    // The faces' graph across uncut edges, and the faces and vertices on a piece's rim.
    neighbours_.resize(graph.face_count());
    rim_face_.assign(graph.face_count(), false);
    rim_vertex_ = graph.boundary_vertex;
    for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
      const auto [f, g] = graph.edge_faces[e];
      if (graph.boundary_edge[e] || cut.seam_edge[e]) {
        if (f != no_face) rim_face_[f] = true;
        if (g != no_face) rim_face_[g] = true;
        if (cut.seam_edge[e]) rim_vertex_[graph.edges[e][0]] = rim_vertex_[graph.edges[e][1]] = true;
        continue;
      }
      neighbours_[f].push_back({g, e});
      neighbours_[g].push_back({f, e});
    }
    // The regions of overlapping faces joined across uncut edges.
    region_.assign(graph.face_count(), no_face);
    for (std::uint32_t seed = 0; seed < graph.face_count(); ++seed) {
      if (!overlapping[seed] || region_[seed] != no_face) continue;
      const auto id = static_cast<std::uint32_t>(region_size_.size());
      region_size_.push_back(0);
      std::vector<std::uint32_t> stack = {seed};
      region_[seed] = id;
      while (!stack.empty()) {
        const std::uint32_t a = stack.back();
        stack.pop_back();
        ++region_size_[id];
        for (const auto& [b, e] : neighbours_[a]) {
          if (overlapping[b] && region_[b] == no_face) region_[b] = id, stack.push_back(b);
        }
      }
    }
  }

  std::uint32_t region(std::uint32_t face) const { return region_[face]; }
  std::size_t region_size(std::uint32_t id) const { return region_size_[id]; }

  // Splits the piece that holds faces f and g (across the cut as it is now) between their overlapping
  // regions, or between the two faces if one region holds both; false, changing nothing, if they are
  // apart already or it cannot, or if either part would keep fewer than smallest_part faces or a
  // hundredth of the piece.
  bool split_between(std::uint32_t f, std::uint32_t g) {
    const std::vector<std::uint32_t> piece = faces_joined_to(f);
    std::vector<bool> in_piece(graph_.face_count(), false), in_s(graph_.face_count(), false), in_t(graph_.face_count(), false);
    for (std::uint32_t a : piece) {
      in_piece[a] = true;
      in_s[a] = region_[f] != region_[g] && region_[a] == region_[f];
      in_t[a] = region_[f] != region_[g] && region_[a] == region_[g];
    }
    if (!in_piece[g]) return false;
    in_s[f] = in_t[g] = true;
    if (!extend_to_rim(in_s, in_t) || !extend_to_rim(in_t, in_s)) return false;
    const std::vector<bool> side = minimum_cut_side(piece, in_s, in_t);
    const auto on_side = static_cast<std::size_t>(std::count(side.begin(), side.end(), true));
    if (std::min(on_side, piece.size() - on_side) < std::max(smallest_part, piece.size() / 100)) return false;
    std::vector<std::uint32_t> cut_edges;
    for (std::uint32_t a = 0; a < side.size(); ++a) {
      if (!side[a]) continue;
      for (const auto& [b, e] : neighbours_[a]) {
        if (!side[b]) cut_edges.push_back(e);
      }
    }
    std::vector<Seam> seams = rim_to_rim_paths(cut_edges);
    if (seams.empty()) return false;
    for (Seam& seam : seams) {
      for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) cut_.seam_edge[graph_.edge_between(seam.vertices[i], seam.vertices[i + 1])] = true;
      cut_.seams.push_back(std::move(seam));
    }
    return true;
  }

 private:
  struct Neighbour {
    std::uint32_t face, edge;
  };

  // Adds to `part` the fewest faces that join it to the rim without entering `other`; false if none do.
  bool extend_to_rim(std::vector<bool>& part, const std::vector<bool>& other) const {
    std::vector<std::uint32_t> from(graph_.face_count(), no_face);
    std::queue<std::uint32_t> queue;
    for (std::uint32_t a = 0; a < part.size(); ++a) {
      if (!part[a]) continue;
      if (rim_face_[a]) return true;
      from[a] = a;
      queue.push(a);
    }
    while (!queue.empty()) {
      const std::uint32_t a = queue.front();
      queue.pop();
      for (const auto& [b, e] : neighbours_[a]) {
        if (from[b] != no_face || other[b]) continue;
        from[b] = a;
        if (rim_face_[b]) {
          for (std::uint32_t c = b; !part[c]; c = from[c]) part[c] = true;
          return true;
        }
        queue.push(b);
      }
    }
    return false;
  }

  // The faces joined to `face` across uncut edges, in the order they are reached.
  std::vector<std::uint32_t> faces_joined_to(std::uint32_t face) const {
    std::vector<bool> reached(graph_.face_count(), false);
    std::vector<std::uint32_t> faces = {face};
    reached[face] = true;
    for (std::size_t next = 0; next < faces.size(); ++next) {
      for (const auto& [b, e] : neighbours_[faces[next]]) {
        if (!reached[b]) reached[b] = true, faces.push_back(b);
      }
    }
    return faces;
  }

  // The faces on s's side of a minimum cut between s and t through `faces` (a piece), each uncut edge
  // costing its 3D length.
  std::vector<bool> minimum_cut_side(const std::vector<std::uint32_t>& faces, const std::vector<bool>& in_s,
                                     const std::vector<bool>& in_t) const {
    std::vector<std::uint32_t> local(graph_.face_count(), no_face);
    for (std::uint32_t k = 0; k < faces.size(); ++k) local[faces[k]] = k;
    const auto source = static_cast<std::uint32_t>(faces.size()), sink = source + 1;
    MaxFlow flow(faces.size() + 2);
    double total = 0.0;
    for (std::uint32_t a : faces) {
      for (const auto& [b, e] : neighbours_[a]) {
        if (a < b) flow.add_edge(local[a], local[b], graph_.edge_length[e]), total += graph_.edge_length[e];
      }
    }
    const double unbounded = 2 * total + 1;
    for (std::uint32_t a : faces) {
      if (in_s[a]) flow.add_edge(source, local[a], unbounded);
      if (in_t[a]) flow.add_edge(local[a], sink, unbounded);
    }
    flow.run(source, sink, 1e-12 * total);
    const std::vector<bool> reached = flow.source_side(source);
    std::vector<bool> side(graph_.face_count(), false);
    for (std::uint32_t a : faces) side[a] = reached[local[a]];
    return side;
  }

  // The cut edges as seams, each from a rim vertex to the next one along them; none if some of them do
  // not lie on such a path (a loop, which would leave a piece that is no disk).
  std::vector<Seam> rim_to_rim_paths(const std::vector<std::uint32_t>& edges) const {
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> at;  // vertex -> its cut edges
    for (std::uint32_t e : edges) at[graph_.edges[e][0]].push_back(e), at[graph_.edges[e][1]].push_back(e);
    std::unordered_map<std::uint32_t, bool> used;
    std::vector<Seam> seams;
    std::vector<std::uint32_t> starts;
    for (const auto& [v, incident] : at) {
      if (rim_vertex_[v]) starts.push_back(v);
    }
    std::sort(starts.begin(), starts.end());  // deterministic
    for (std::uint32_t start : starts) {
      for (;;) {
        Seam seam;
        seam.reason = SeamReason::overlap;
        seam.vertices = {start};
        for (std::uint32_t v = start;;) {
          std::uint32_t step = no_edge;
          for (std::uint32_t e : at[v]) {
            if (!used[e]) {
              step = e;
              break;
            }
          }
          if (step == no_edge) break;
          used[step] = true;
          v = graph_.edges[step][0] == v ? graph_.edges[step][1] : graph_.edges[step][0];
          seam.vertices.push_back(v);
          if (rim_vertex_[v]) break;
        }
        if (seam.vertices.size() == 1) break;  // no edge left at start
        if (!rim_vertex_[seam.vertices.back()]) return {};
        seams.push_back(std::move(seam));
      }
    }
    if (std::any_of(edges.begin(), edges.end(), [&](std::uint32_t e) { return !used[e]; })) return {};
    return seams;
  }

  const MeshGraph& graph_;
  CutGraph& cut_;
  std::vector<std::vector<Neighbour>> neighbours_;  // per face, across uncut edges
  std::vector<bool> rim_face_, rim_vertex_;
  std::vector<std::uint32_t> region_;     // per face: its region of overlapping faces, or no_face
  std::vector<std::size_t> region_size_;  // per region: its faces
};

}  // namespace

std::vector<bool> overlapping_faces(const OpenedMesh& opened, std::span<const Vec2> uv) {
  std::vector<bool> overlapping(opened.faces.size(), false);
  for (const auto& [f, g] : overlapping_pairs(opened, uv)) overlapping[f] = overlapping[g] = true;
  return overlapping;
}

std::size_t add_overlap_cuts(const MeshGraph& graph, const OpenedMesh& opened, std::span<const Vec2> uv, CutGraph& cut,
                             std::size_t budget) {
  const auto pairs = overlapping_pairs(opened, uv);
  std::vector<bool> overlapping(opened.faces.size(), false);
  for (const auto& [f, g] : pairs) overlapping[f] = overlapping[g] = true;
  std::optional<PieceSplitter> splitter(std::in_place, graph, cut, overlapping);
  // One candidate per pair of overlapping regions (its first pair of faces), the largest overlaps of
  // each piece first.
  struct Candidate {
    std::uint32_t piece;
    std::size_t faces;  // in its regions
    std::uint32_t f, g;
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, Candidate> by_regions;
  for (const auto& [f, g] : pairs) {
    const std::uint32_t r = splitter->region(f), q = splitter->region(g);
    const std::size_t faces = splitter->region_size(r) + (r != q ? splitter->region_size(q) : 0);
    by_regions.try_emplace({std::min(r, q), std::max(r, q)}, Candidate{opened.piece[f], faces, f, g});
  }
  std::vector<Candidate> candidates;
  for (const auto& [regions, candidate] : by_regions) candidates.push_back(candidate);
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.piece, b.faces, a.f, a.g) < std::tie(b.piece, a.faces, b.f, b.g);
  });
  // Several splits of a piece on one layout save rounds of relaxing; the splitter is rebuilt on the cut
  // after each, so that the next one works on the piece's parts.
  std::vector<int> attempts(opened.pieces.size(), 0);
  std::size_t count = 0;
  for (const Candidate& c : candidates) {
    if (count == budget) break;
    if (attempts[c.piece]++ == max_attempts_per_piece) continue;
    if (!splitter->split_between(c.f, c.g)) continue;
    ++count;
    splitter.emplace(graph, cut, overlapping);
  }
  return count;
}

}  // namespace flatcut
