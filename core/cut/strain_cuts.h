// The strain strategy's cuts: after a flattening, cuts into the regions where it stretched or shrank the
// surface past the bound, several per round, spread apart. Sources are the vertices off the cut whose
// largest face strain exceeds the bound, in pieces that do not meet it, taken farthest from the cut
// first (a cut from there runs through the whole region to its nearest rim, where one from a peak
// near the rim would only nick it); each is cut to the cut by PathGeneration (steepest descent by
// eq. 1 on the boundary distance map, updated incrementally after each cut), and a source closer than
// `spacing` to a cut made earlier in the same round is skipped: that cut relieves it, or the next
// flattening shows it did not. No source lies in the cut's forbidden region, and no cut passes it.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/cut/cut_graph.h"
#include "core/cut/open_along_seams.h"

namespace flatcut {

struct StrainCutOptions {
  double bound = 0.05;     // strain a face may have
  std::size_t budget = 0;  // cuts to add at most
  // Sources of one round lie at least this share of the square root of their piece's 3D area apart
  // (along mesh edges) from the round's other cuts.
  double spacing = 0.25;
  DistanceMapMethod map = DistanceMapMethod::adaptive;
  // A cut shorter than this share of its piece's diameter (its 3D bounding box's diagonal) is not made:
  // a dart too short to sew (the min_dart_length parameter).
  double min_length = 0.02;
  // Per mesh vertex, whether it may be a source (with a mirror, the vertices whose cuts the pair
  // makes: leading_vertices()); empty: every vertex.
  std::vector<bool> sources{};
};

// strain: per face of `opened` (face k is mesh face k); cut_piece: per piece of `opened`, whether
// its strain calls for cuts. Adds the cuts to `cut` (reason `strain`, `vertex` the source) and
// returns how many.
std::size_t add_strain_cuts(const MeshGraph& graph, const OpenedMesh& opened, std::span<const double> strain,
                            const std::vector<bool>& cut_piece, CutGraph& cut, const StrainCutOptions& options);

}  // namespace flatcut
