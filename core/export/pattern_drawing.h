// What the pattern files draw, worked out once per pattern for every writer (SVG, DXF, AAMA DXF, PDF):
// each piece's sew line (its outline in the flattened pattern), its cut line (the sew line offset by
// the seam allowance), the seams' notches, a label and a grain line. All in the pattern's coordinates
// and units.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/cut/cut_graph.h"
#include "core/cut/open_along_seams.h"
#include "core/flatten/spring_flattening.h"
#include "core/mesh/mesh_graph.h"
#include "core/pattern/pattern_metrics.h"

namespace flatcut {

struct PatternView {
  const MeshGraph& graph;            // the mesh that was cut
  const CutGraph& cut;               // its seams
  const OpenedMesh& opened;          // the opened mesh
  std::span<const Vec3> positions;   // 3D per opened vertex
  std::span<const Vec2> uv;          // 2D per opened vertex
  const PatternMetrics& metrics;
  std::string units = "mm";          // of the coordinates: mm, cm, m, in, or anything (written as is)
  double seam_allowance = 0.0;       // in those units: the cut line's distance outside the sew line
  double notch_spacing = 0.0;        // between a seam's notches (seam_notches.h); 0: at its ends only
  std::string job{};                 // named on every piece's label (the job's id, or the mesh's name)
  // Allowances other than seam_allowance: of the surface's own boundary (hems, necklines, cuffs), and
  // of single seams, by their index in cut.seams.
  std::optional<double> hem_allowance{};
  std::map<std::size_t, double> seam_allowances{};
  // The strain bound the job held the pattern to (max_strain): the strain picture's scale is white at it.
  double strain_bound = 0.05;
};

// A boundary edge of the opened mesh, as opened vertex ids, and whether it is a seam (not the
// surface's own boundary).
struct OutlineEdge {
  std::uint32_t from, to;
  bool seam;
};

// A notch: its point on a piece's sew line, the unit direction out of the piece there, and its
// seam's allowance.
struct Notch {
  Vec2 at;
  Vec2 outward;
  std::uint32_t piece;
  double allowance;
};

// A piece's label: its lines centred on `at`, each `height` tall: the piece's name P1, P2, ...,
// "cut 1" (or "cut 1, pair with P7 mirrored": mirror_of below), the job (when named) and the units.
struct PieceLabel {
  Vec2 at;
  double height;
  std::vector<std::string> lines;
};

struct PatternDrawing {
  explicit PatternDrawing(const PatternView& view);

  const PatternView& view;
  // The sew lines: closed loops of opened vertices (per piece a disk has one), with each loop's piece.
  std::vector<std::vector<std::uint32_t>> loops;
  std::vector<std::uint32_t> loop_piece;
  std::vector<OutlineEdge> edges;  // every outline edge, loop by loop
  std::vector<double> edge_allowance;  // per edge: its seam's allowance, or the hem's
  bool has_allowance = false;          // some edge has one, so the pieces have cut lines
  // Per piece its cut line's loops (the first the outer one); empty without a seam allowance.
  std::vector<std::vector<std::vector<Vec2>>> cut_lines;
  std::vector<Notch> notches;
  std::vector<PieceLabel> labels;  // per piece
  // Per piece, the piece that is its mirror image (a left and a right sleeve), if one is: same area
  // and outline length to half a per cent, and the outlines within 1 % of the piece's size of each
  // other once one is mirrored and both are laid on their principal axes. Its label says so.
  std::vector<std::optional<std::size_t>> mirror_of;
  // Per piece its grain line: the pattern's y axis (pattern_layout.h), the run of the vertical
  // through the label that stays inside the piece, shortened by a tenth at each end.
  std::vector<std::array<Vec2, 2>> grain_lines;
  Vec2 low{0.0, 0.0}, high{0.0, 0.0};  // the box of every sew and cut line

  // Appended rather than "P" + to_string(), which GCC 12 at -O3 warns of falsely (-Wrestrict).
  std::string piece_name(std::size_t piece) const { return std::string("P").append(std::to_string(piece + 1)); }
  std::vector<Vec2> sew_loop(std::size_t loop) const;  // loops[loop]'s corners
};

// Millimetres in one of the length units the outputs know: mm 1, cm 10, m 1000, in 25.4; none for
// any other unit (which the files write as it is).
std::optional<double> millimetres_per_unit(std::string_view units);

// The notch marks as the SVG and the plain DXF draw them: from each notch on the sew line out half its
// seam's allowance into it; none where the seam has no allowance.
std::vector<std::array<Vec2, 2>> notch_marks(const PatternDrawing& drawing);

}  // namespace flatcut
