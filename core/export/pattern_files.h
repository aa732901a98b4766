// The flattened pattern as files that garment and CAD tools open, at true scale:
//  - OBJ: 3D positions with a `vt` per opened vertex, one group per piece;
//  - SVG: each piece's outline (its sew line, dashed when there is a seam allowance) and cut line, its
//    seams in red on top, optionally faces shaded by edge strain;
//  - DXF (R12, written with dxflib): each outline (sew line) as a closed POLYLINE on layer OUTLINE, each
//    cut line on layer CUT, seams as LINEs on layer SEAM;
//  - DXF in the AAMA / ASTM D6673 layout (R12, dxflib): a block per piece holding its boundary (the cut
//    line) on layer 1 with its turn points (2) and curve points (3), notches (4), grain line (7), sew
//    line (14), piece system text (1) and annotation (15); one INSERT of each block where the pattern
//    lays the piece out, and the style system text. Coordinates in mm (units mm, cm, m) or inches (in).
// With a seam allowance the SVG and plain DXF draw the seams' notches as marks from the sew line out
// into the allowance, half its width long (SVG group "notches", DXF layer NOTCH). Both label each
// piece inside it, where it is widest: its name P1, P2, ..., "cut 1", the job and the units (SVG group
// "labels", DXF layer ANNOTATION).
#pragma once

#include <ostream>
#include <string>

#include "core/export/pattern_drawing.h"

namespace flatcut {

void write_pattern_obj(std::ostream& out, const PatternView& pattern);
// strain_colours: shade each face from white (no strain) to red (the pattern's largest strain).
void write_pattern_svg(std::ostream& out, const PatternDrawing& drawing, bool strain_colours = false);
void write_pattern_dxf(std::ostream& out, const PatternDrawing& drawing);
void write_pattern_dxf_aama(std::ostream& out, const PatternDrawing& drawing);

// A coordinate as the pattern files write it: as printf's %.9g would, whatever the locale.
std::string pattern_number(double value);

}  // namespace flatcut
