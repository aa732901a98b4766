// The flattened pattern as files that garment and CAD tools open, at true scale:
//  - OBJ: 3D positions with a `vt` per opened vertex, one group per piece;
//  - SVG: each piece's outline (its sew line, dashed when there is a seam allowance) and cut line, its
//    seams in red on top, optionally faces shaded by edge strain;
//  - DXF (R12): each outline (sew line) as a closed POLYLINE on layer OUTLINE, each cut line on layer
//    CUT, seams as LINEs on layer SEAM.
// With a seam allowance both draw the seams' notches as marks from the sew line out into the allowance,
// half its width long (SVG group "notches", DXF layer NOTCH). Both label each piece inside it, where it
// is widest: its name P1, P2, ..., "cut 1", the job and the units (SVG group "labels", DXF layer
// ANNOTATION).
#pragma once

#include <ostream>
#include <span>
#include <string>

#include "core/cut/cut_graph.h"
#include "core/cut/open_along_seams.h"
#include "core/pattern/pattern_metrics.h"
#include "core/flatten/spring_flattening.h"
#include "core/mesh/mesh_graph.h"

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
};

void write_pattern_obj(std::ostream& out, const PatternView& pattern);
// strain_colours: shade each face from white (no strain) to red (the pattern's largest strain).
void write_pattern_svg(std::ostream& out, const PatternView& pattern, bool strain_colours = false);
void write_pattern_dxf(std::ostream& out, const PatternView& pattern);

}  // namespace flatcut
