// How far a flattened pattern is from its 3D surface, by definitions a sewer or a CAD user can check:
//   area_distortion        = sum |A_2D - A_3D| / sum A_3D over faces
//   edge_length_distortion = sum |l_2D - l_3D| / sum l_3D over the edges of the opened mesh
//   max_edge_strain        = max |l_2D - l_3D| / l_3D over those edges
//   flipped_triangles      = faces whose 2D orientation is reversed (signed area <= 0; Definition 1.2)
//   stretch_l2, stretch_linf: Sander et al. (2001) texture stretch of the map from the pattern to the
//     surface, at true scale (1 for an isometry): per face the singular values G >= g of its Jacobian,
//     L2 = sqrt(sum (G^2 + g^2)/2 * A_3D / sum A_3D), Linf = max G.
//   outline_crossings      = pairs of outline (boundary) edges of the same piece that cross in the
//     pattern: a piece with none lies in the plane without overlapping itself, which no flipped
//     triangle does not imply (a flap can fold over the rest with every triangle kept positive).
//   overlap_share          = sum over pairs of faces of one piece that share no vertex of the area
//     they share in the pattern, / sum |A_2D|: how much of the pattern lies over itself.
// plus per-face area ratio A_2D / A_3D and maximum edge strain (for heat maps), and for every seam the
// 2D lengths of its two sides, which a sewer joins.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/cut/cut_graph.h"
#include "core/cut/open_along_seams.h"
#include "core/flatten/spring_flattening.h"
#include "core/mesh/mesh_graph.h"

namespace flatcut {

struct SeamSides {
  double left = 0.0;   // 2D length along the faces on the left of the seam's direction
  double right = 0.0;  // along the faces on its right (0 for a seam side on the boundary: none there)
  double difference = 0.0;  // |left - right|
  double largest_edge_difference = 0.0;  // of its edges' two copies, the largest |left - right|
  // The flatten job's: why the sides differ by over half a per cent of their length; empty otherwise.
  std::string why{};
};

// For each edge a -> b of `seam`, in order, calls visit(face, corner_of_a, corner_of_b, on_left) for each
// face on it: the face that runs a -> b is on the seam's left, the other on its right.
template <typename Visit>
void for_each_seam_face(const MeshGraph& graph, const Seam& seam, Visit visit) {
  for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) {
    const std::uint32_t a = seam.vertices[i], b = seam.vertices[i + 1];
    for (std::uint32_t f : graph.edge_faces[graph.edge_between(a, b)]) {
      if (f == no_face) continue;
      const auto& corners = graph.faces[f];
      std::size_t at_a = 0;
      while (corners[at_a] != a) ++at_a;
      const bool runs_a_to_b = corners[(at_a + 1) % 3] == b;
      visit(f, at_a, runs_a_to_b ? (at_a + 1) % 3 : (at_a + 2) % 3, runs_a_to_b);
    }
  }
}

struct PatternMetrics {
  double area_distortion = 0.0;
  double edge_length_distortion = 0.0;
  double max_edge_strain = 0.0;
  std::size_t flipped_triangles = 0;
  double stretch_l2 = 0.0;
  double stretch_linf = 0.0;
  std::size_t outline_crossings = 0;
  double overlap_share = 0.0;
  std::vector<double> face_area_ratio;   // per face
  std::vector<double> face_max_strain;   // per face
  std::vector<bool> face_flipped;        // per face
  std::vector<SeamSides> seam_sides;     // per seam of the cut graph
};

// positions: 3D per opened vertex; uv: 2D per opened vertex. graph and cut: the mesh the opened mesh
// came from and its seams. with_overlap_share false leaves overlap_share at 0, for the flip-cut
// rounds, which look only at flips: the search for overlapping faces is not free.
PatternMetrics measure_pattern(const MeshGraph& graph, const CutGraph& cut, const OpenedMesh& opened,
                               std::span<const Vec3> positions, std::span<const Vec2> uv, bool with_overlap_share = true);

// The metric outline_crossings alone: the pairs of outline edges of one piece that cross in `uv`.
std::size_t count_outline_crossings(const OpenedMesh& opened, std::span<const Vec2> uv);
// The same per piece.
std::vector<std::size_t> outline_crossings_by_piece(const OpenedMesh& opened, std::span<const Vec2> uv);

// The metric overlap_share of `uv`, given its other metrics: 0 without a search where no triangle is
// flipped and no outline crosses itself, since then as many of a piece's triangles lie over a point
// as its outline winds around it (each counts once, positive, in the degree of the map), which for an
// outline that does not cross itself is at most one; else overlap_share(opened, uv).
double overlap_share_of(const PatternMetrics& metrics, const OpenedMesh& opened, std::span<const Vec2> uv);

}  // namespace flatcut
