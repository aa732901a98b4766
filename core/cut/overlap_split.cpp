#include "core/cut/overlap_split.h"

#include <algorithm>
#include <limits>
#include <map>
#include <queue>
#include <tuple>
#include <utility>

#include "core/pattern/pattern_overlaps.h"
#include "core/mesh/vector_math.h"

namespace flatcut {
namespace {

// A split must leave both parts at least this many faces, and a hundredth of the piece: the smallest
// overlaps (a seam's two sides pressed over each other near its end) would otherwise be cut off as
// crumbs of a few triangles.
constexpr std::size_t smallest_part = 32;

// Pairs of overlapping layers tried per piece and layout.
constexpr int max_attempts_per_piece = 4;

class PieceSplitter {
 public:
  PieceSplitter(const MeshGraph& graph, const OpenedMesh& opened, CutGraph& cut,
                std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs, double min_part_area)
      : graph_(graph), opened_(opened), cut_(cut), min_part_area_(min_part_area) {
    std::vector<bool> overlapping(graph.face_count(), false);
    for (const auto& [f, g] : pairs) overlapping[f] = overlapping[g] = true;
    // The faces' graph across uncut edges, and the faces on a piece's rim.
    neighbours_.resize(graph.face_count());
    rim_face_.assign(graph.face_count(), false);
    for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
      const auto [f, g] = graph.edge_faces[e];
      if (graph.boundary_edge[e] || cut.seam_edge[e]) {
        if (f != no_face) rim_face_[f] = true;
        if (g != no_face) rim_face_[g] = true;
        continue;
      }
      neighbours_[f].push_back({g, e});
      neighbours_[g].push_back({f, e});
    }
    // Faces that overlap each other lie in different sheets of the pattern, so they are coloured apart,
    // breadth first over the pairs (a face under two sheets keeps its first colour). A layer is then a
    // region of overlapping faces of one colour joined across uncut edges: what one split separates.
    std::vector<std::vector<std::uint32_t>> over(graph.face_count());
    for (const auto& [f, g] : pairs) over[f].push_back(g), over[g].push_back(f);
    std::vector<std::int8_t> sheet(graph.face_count(), -1);
    for (std::uint32_t seed = 0; seed < graph.face_count(); ++seed) {
      if (!overlapping[seed] || sheet[seed] >= 0) continue;
      std::queue<std::uint32_t> queue;
      sheet[seed] = 0;
      queue.push(seed);
      while (!queue.empty()) {
        const std::uint32_t a = queue.front();
        queue.pop();
        for (std::uint32_t b : over[a]) {
          if (sheet[b] < 0) sheet[b] = static_cast<std::int8_t>(1 - sheet[a]), queue.push(b);
        }
      }
    }
    layer_.assign(graph.face_count(), no_face);
    for (std::uint32_t seed = 0; seed < graph.face_count(); ++seed) {
      if (!overlapping[seed] || layer_[seed] != no_face) continue;
      const auto id = static_cast<std::uint32_t>(layer_size_.size());
      layer_size_.push_back(0);
      std::vector<std::uint32_t> stack = {seed};
      layer_[seed] = id;
      while (!stack.empty()) {
        const std::uint32_t a = stack.back();
        stack.pop_back();
        ++layer_size_[id];
        for (const auto& [b, e] : neighbours_[a]) {
          if (overlapping[b] && layer_[b] == no_face && sheet[b] == sheet[seed]) layer_[b] = id, stack.push_back(b);
        }
      }
    }
  }

  std::uint32_t layer(std::uint32_t face) const { return layer_[face]; }
  std::size_t layer_size(std::uint32_t id) const { return layer_size_[id]; }

  // Splits the piece of faces f and g between their layers (between the two faces, if one layer
  // holds both); false, changing nothing, if it cannot, or if either part would keep fewer than
  // smallest_part faces or a hundredth of the piece, or less than min_part_area.
  bool split_between(std::uint32_t f, std::uint32_t g) {
    const std::uint32_t piece = opened_.piece[f];
    std::vector<bool> in_s(graph_.face_count(), false), in_t(graph_.face_count(), false);
    std::size_t piece_faces = 0;
    for (std::uint32_t a = 0; a < graph_.face_count(); ++a) {
      if (opened_.piece[a] != piece) continue;
      ++piece_faces;
      in_s[a] = layer_[f] != layer_[g] && layer_[a] == layer_[f];
      in_t[a] = layer_[f] != layer_[g] && layer_[a] == layer_[g];
    }
    in_s[f] = in_t[g] = true;
    if (!extend_to_rim(in_s, in_t) || !extend_to_rim(in_t, in_s)) return false;
    const std::vector<std::uint32_t> path = shortest_separating_path(piece, in_s, in_t);
    if (path.empty()) return false;
    std::vector<bool> cut_edge(graph_.edge_count(), false);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) cut_edge[graph_.edge_between(path[i], path[i + 1])] = true;
    const std::vector<bool> with_f = faces_joined(f, cut_edge);
    const auto kept = static_cast<std::size_t>(std::count(with_f.begin(), with_f.end(), true));
    if (with_f[g] || std::min(kept, piece_faces - kept) < std::max(smallest_part, piece_faces / 100)) return false;
    if (min_part_area_ > 0) {
      double kept_area = 0.0, other_area = 0.0;
      for (std::uint32_t a = 0; a < graph_.face_count(); ++a) {
        if (opened_.piece[a] != piece) continue;
        const auto& c = graph_.faces[a];
        (with_f[a] ? kept_area : other_area) +=
            0.5 * doubled_area(graph_.positions[c[0]], graph_.positions[c[1]], graph_.positions[c[2]]);
      }
      if (std::min(kept_area, other_area) < min_part_area_) return false;
    }
    for (std::uint32_t e = 0; e < graph_.edge_count(); ++e) {
      if (cut_edge[e]) cut_.seam_edge[e] = true;
    }
    Seam seam;
    seam.reason = SeamReason::overlap;
    seam.vertices = path;
    cut_.seams.push_back(std::move(seam));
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

  // Per face: whether it is joined to `face` across edges neither cut nor in `cut_edge`.
  std::vector<bool> faces_joined(std::uint32_t face, const std::vector<bool>& cut_edge) const {
    std::vector<bool> reached(graph_.face_count(), false);
    std::vector<std::uint32_t> stack = {face};
    reached[face] = true;
    while (!stack.empty()) {
      const std::uint32_t a = stack.back();
      stack.pop_back();
      for (const auto& [b, e] : neighbours_[a]) {
        if (!reached[b] && !cut_edge[e]) reached[b] = true, stack.push_back(b);
      }
    }
    return reached;
  }

  // The shortest cut between s and t, both joined to the piece's rim (a disk): by planar duality, the
  // shortest path along the piece's inner edges from one stretch of the rim between their contacts to
  // the other, crossing neither (no edge between two of s's faces or two of t's) and touching the rim
  // only at its ends. Mesh vertices, from end to end; empty if s and t meet the rim alternately (no
  // single cut parts them) or nothing joins the two stretches.
  std::vector<std::uint32_t> shortest_separating_path(std::uint32_t piece, const std::vector<bool>& in_s,
                                                      const std::vector<bool>& in_t) const {
    const TriMesh& mesh = opened_.topology;
    // The rim, its edges in order around the piece, each marked by the part its face is in.
    OpenMesh::SmartHalfedgeHandle start;
    for (auto h : mesh.halfedges()) {
      if (h.is_boundary() && opened_.piece[static_cast<std::size_t>(h.opp().face().idx())] == piece) {
        start = h;
        break;
      }
    }
    if (!start.is_valid()) return {};
    enum Mark : std::uint8_t { neither, s_part, t_part };
    std::vector<OpenMesh::SmartHalfedgeHandle> rim;
    std::vector<Mark> mark;
    for (auto h = start; rim.empty() || h != start; h = h.next()) {
      const auto face = static_cast<std::size_t>(h.opp().face().idx());
      rim.push_back(h);
      mark.push_back(in_s[face] ? s_part : in_t[face] ? t_part : neither);
    }
    // Rotate so that the rim starts with an edge of s; then it must run s..., t..., with the stretches
    // between them (edges of neither, possibly none) once on each side.
    const auto first_s = std::find(mark.begin(), mark.end(), s_part);
    if (first_s == mark.end() || std::find(mark.begin(), mark.end(), t_part) == mark.end()) return {};
    const auto shift = first_s - mark.begin();
    std::rotate(rim.begin(), rim.begin() + shift, rim.end());
    std::rotate(mark.begin(), mark.begin() + shift, mark.end());
    // Contacts in order, neither-edges skipped: s to t and t to s once each.
    std::vector<Mark> contacts;
    for (Mark m : mark) {
      if (m != neither && (contacts.empty() || contacts.back() != m)) contacts.push_back(m);
    }
    if (contacts.size() > 1 && contacts.front() == contacts.back()) contacts.pop_back();
    if (contacts.size() != 2) return {};
    // The two stretches: the vertices from the last s edge to the first t edge, and from the last t
    // edge back to the first s edge (h runs from h.from() to h.to() along the rim).
    std::size_t last_s = 0, first_t = 0, last_t = 0;
    for (std::size_t k = 0; k < mark.size(); ++k) {
      if (mark[k] == s_part && first_t == 0) last_s = k;
      if (mark[k] == t_part && first_t == 0) first_t = k;
      if (mark[k] == t_part) last_t = k;
    }
    std::vector<std::int8_t> stretch(mesh.n_vertices(), -1);  // 0 or 1: on that stretch of the rim
    for (std::size_t k = last_s; k < first_t; ++k) stretch[static_cast<std::size_t>(rim[k].to().idx())] = 0;
    for (std::size_t k = last_t; k < rim.size(); ++k) stretch[static_cast<std::size_t>(rim[k].to().idx())] = 1;
    // Dijkstra from stretch 0 to stretch 1 over the piece's inner edges.
    const auto length = [&](std::uint32_t a, std::uint32_t b) {
      return distance(graph_.positions[opened_.source_vertex[a]], graph_.positions[opened_.source_vertex[b]]);
    };
    std::vector<double> dist(mesh.n_vertices(), std::numeric_limits<double>::infinity());
    std::vector<std::uint32_t> from(mesh.n_vertices(), UINT32_MAX);
    using Entry = std::pair<double, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    const auto forbidden = [&](std::uint32_t v) { return !cut_.forbidden.empty() && cut_.forbidden[opened_.source_vertex[v]]; };
    for (std::uint32_t v = 0; v < mesh.n_vertices(); ++v) {
      if (stretch[v] == 0 && !forbidden(v)) dist[v] = 0.0, queue.push({0.0, v});
    }
    std::uint32_t reached = UINT32_MAX;
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;
      if (stretch[v] == 1) {
        reached = v;
        break;
      }
      const auto vertex = mesh.vertex_handle(static_cast<int>(v));
      // Only a start may lie on the rim; the path leaves it and meets it again at its end.
      if (stretch[v] != 0 && mesh.is_boundary(vertex)) continue;
      for (auto h : mesh.voh_range(vertex)) {
        if (h.edge().is_boundary()) continue;
        const auto f = static_cast<std::size_t>(h.face().idx()), g = static_cast<std::size_t>(h.opp().face().idx());
        if ((in_s[f] && in_s[g]) || (in_t[f] && in_t[g])) continue;  // it would part s or t itself
        const auto w = static_cast<std::uint32_t>(h.to().idx());
        if (stretch[w] == 0 || forbidden(w)) continue;
        const double through = d + length(v, w);
        if (through < dist[w]) dist[w] = through, from[w] = v, queue.push({through, w});
      }
    }
    if (reached == UINT32_MAX) return {};
    std::vector<std::uint32_t> path;
    for (std::uint32_t v = reached; v != UINT32_MAX; v = from[v]) path.push_back(opened_.source_vertex[v]);
    return path;
  }

  const MeshGraph& graph_;
  const OpenedMesh& opened_;
  CutGraph& cut_;
  std::vector<std::vector<Neighbour>> neighbours_;  // per face, across uncut edges
  double min_part_area_;
  std::vector<bool> rim_face_;
  std::vector<std::uint32_t> layer_;     // per face: its layer of overlapping faces, or no_face
  std::vector<std::size_t> layer_size_;  // per layer: its faces
};

}  // namespace

std::size_t add_overlap_cuts(const MeshGraph& graph, const OpenedMesh& opened, std::span<const Vec2> uv, CutGraph& cut,
                             std::size_t budget, double min_part_area, const std::vector<bool>& split_piece) {
  const auto pairs = overlapping_face_pairs(opened, uv);
  PieceSplitter splitter(graph, opened, cut, pairs, min_part_area);
  // One candidate per pair of overlapping layers (its first pair of faces), the largest of each piece
  // first.
  struct Candidate {
    std::uint32_t piece;
    std::size_t faces;  // in its layers
    std::uint32_t f, g;
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, Candidate> by_layers;
  for (const auto& [f, g] : pairs) {
    const std::uint32_t r = splitter.layer(f), q = splitter.layer(g);
    const std::size_t faces = splitter.layer_size(r) + (r != q ? splitter.layer_size(q) : 0);
    by_layers.try_emplace({std::min(r, q), std::max(r, q)}, Candidate{opened.piece[f], faces, f, g});
  }
  std::vector<Candidate> candidates;
  for (const auto& [layers, candidate] : by_layers) candidates.push_back(candidate);
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.piece, b.faces, a.f, a.g) < std::tie(b.piece, a.faces, b.f, b.g);
  });
  std::vector<int> attempts(opened.pieces.size(), 0);
  std::vector<bool> split(opened.pieces.size(), false);
  std::size_t count = 0;
  for (const Candidate& c : candidates) {
    if (count == budget) break;
    // One split per piece and layout (the opened mesh describes the pieces before this call's cuts);
    // its other overlaps wait for the halves' own layouts.
    if ((!split_piece.empty() && !split_piece[c.piece]) || split[c.piece] || attempts[c.piece]++ == max_attempts_per_piece) continue;
    if (splitter.split_between(c.f, c.g)) split[c.piece] = true, ++count;
  }
  return count;
}

}  // namespace flatcut
