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
// piece inside it, where it is widest: its name P1, P2, ..., "cut 1" (or "cut 1, pair with P7
// mirrored"), the job and the units (SVG group "labels", DXF layer ANNOTATION).
#pragma once

#include <ostream>
#include <string>

#include "core/export/marker_nesting.h"
#include "core/export/pattern_drawing.h"

namespace flatcut {

void write_pattern_obj(std::ostream& out, const PatternView& pattern);
// strain_colours: shade each face from white (no strain) to red (the pattern's largest strain).
void write_pattern_svg(std::ostream& out, const PatternDrawing& drawing, bool strain_colours = false);
void write_pattern_dxf(std::ostream& out, const PatternDrawing& drawing);
void write_pattern_dxf_aama(std::ostream& out, const PatternDrawing& drawing);

// The marker (marker_nesting.h): each piece's outer cut line (its sew line without an allowance)
// nested on a strip; each point of a piece goes where MarkerPlacement takes it. The files draw the
// strip with its length along x (SVG, true scale; DXF layers STRIP, CUT, ANNOTATION).
std::vector<std::vector<Vec2>> marker_outlines(const PatternDrawing& drawing);
Marker nest_pattern(const PatternDrawing& drawing, const NestOptions& options);
struct MarkerPlacement {
  NestedPiece piece;
  Vec2 operator()(const Vec2& q) const;  // the pattern's point on the strip
};
void write_marker_svg(std::ostream& out, const PatternDrawing& drawing, const Marker& marker);
void write_marker_dxf(std::ostream& out, const PatternDrawing& drawing, const Marker& marker);

// A coordinate as the pattern files write it: as printf's %.9g would, whatever the locale.
std::string pattern_number(double value);
// `text` with XML's five special characters as entities, for element content and attribute values.
std::string xml_escaped(std::string_view text);

}  // namespace flatcut
