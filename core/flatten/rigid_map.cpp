#include "core/flatten/rigid_map.h"

#include "core/flatten/conformal_map.h"
#include "core/flatten/piece_layout.h"
#include "core/flatten/tutte_embedding.h"
#include "core/flatten/unfolding.h"

namespace flatcut {

using namespace flattening;

Flattening map_pieces_rigidly(const OpenedMesh& opened, std::span<const Vec3> positions, int iterations,
                              double relative_tolerance,
                              std::span<const Vec2> start, std::span<const std::optional<PieceFlattening>> settled) {
  Flattening result;
  result.uv.assign(opened.source_vertex.size(), {0.0, 0.0});
  const auto pieces = faces_by_piece(opened);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    if (keep_settled_piece(opened, pieces[p], start, settled, p, result)) continue;
    PieceLayout layout(opened, positions, pieces[p]);
    PieceFlattening report;
    if (!start.empty()) {
      layout.take_layout(start);
    } else if (!conformal_map(layout)) {
      ++report.solver_failures;
      if (!embed_in_circle(layout)) ++report.solver_failures;
    }
    const flattening::Unfolding unfolding = unfold(layout, iterations, false, true, relative_tolerance);
    if (unfolding.solver_failed) {
      ++report.solver_failures;
      report.status = RelaxationStatus::solver_failed;
    } else {
      report.iterations = unfolding.steps;
    }
    layout.put_layout(result.uv);
    result.pieces.push_back(report);
  }
  return result;
}

}  // namespace flatcut
