#include "core/cut/strain_cuts.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/mesh/vector_math.h"

namespace flatcut {

std::size_t add_strain_cuts(const MeshGraph& graph, const OpenedMesh& opened, std::span<const double> strain,
                            const std::vector<bool>& cut_piece, CutGraph& cut, const StrainCutOptions& options) {
  const std::size_t n = graph.vertex_count();
  DistanceMap to_cut = map_outside_forbidden(graph, cut, options.map, cut_vertices(graph, cut));
  // Per vertex, the largest strain of its faces in the pieces to cut, and the piece (a vertex off the
  // cut has all its faces in one piece).
  std::vector<double> vertex_strain(n, 0.0);
  std::vector<std::uint32_t> vertex_piece(n, UINT32_MAX);
  std::vector<double> piece_area(opened.pieces.size(), 0.0);
  std::vector<std::array<Vec3, 2>> piece_box(opened.pieces.size(), {Vec3{INFINITY, INFINITY, INFINITY}, Vec3{-INFINITY, -INFINITY, -INFINITY}});
  for (std::uint32_t f = 0; f < graph.face_count(); ++f) {
    const std::uint32_t piece = opened.piece[f];
    const auto& c = graph.faces[f];
    piece_area[piece] += 0.5 * doubled_area(graph.positions[c[0]], graph.positions[c[1]], graph.positions[c[2]]);
    for (std::uint32_t v : c) {
      for (std::size_t k = 0; k < 3; ++k) {
        piece_box[piece][0][k] = std::min(piece_box[piece][0][k], graph.positions[v][k]);
        piece_box[piece][1][k] = std::max(piece_box[piece][1][k], graph.positions[v][k]);
      }
    }
    if (!cut_piece[piece]) continue;
    for (std::uint32_t v : c) {
      vertex_strain[v] = std::max(vertex_strain[v], strain[f]);
      vertex_piece[v] = piece;
    }
  }
  std::vector<std::uint32_t> sources;
  for (std::uint32_t v = 0; v < n; ++v) {
    // A source in the forbidden region, or beyond it from the cut, is no source: its piece is reported.
    if (!to_cut.is_seed(v) && std::isfinite(to_cut[v]) && vertex_piece[v] != UINT32_MAX && vertex_strain[v] > options.bound &&
        (options.sources.empty() || options.sources[v])) {
      sources.push_back(v);
    }
  }
  std::sort(sources.begin(), sources.end(), [&](std::uint32_t a, std::uint32_t b) {
    return to_cut[a] != to_cut[b] ? to_cut[a] > to_cut[b] : a < b;
  });
  DistanceMap to_round_cuts(graph, DistanceMapMethod::exact);  // this round's cuts only
  to_round_cuts.reset({});
  std::size_t added = 0;
  for (std::uint32_t source : sources) {
    if (added == options.budget) break;
    if (to_cut.is_seed(source)) continue;  // an earlier cut of the round passed through it
    if (to_round_cuts[source] < options.spacing * std::sqrt(piece_area[vertex_piece[source]])) continue;
    SeamPath path = descend_to_seeds(graph, to_cut, source);
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < path.vertices.size(); ++i) length += distance(graph.positions[path.vertices[i]], graph.positions[path.vertices[i + 1]]);
    const auto& box = piece_box[vertex_piece[source]];
    if (length < options.min_length * distance(box[0], box[1])) continue;  // a dart too short to sew
    to_cut.add_seeds(path.vertices);
    to_round_cuts.add_seeds(path.vertices);
    add_descended_seam(graph, cut, std::move(path), SeamReason::strain, source);
    ++added;
  }
  return added;
}

}  // namespace flatcut
