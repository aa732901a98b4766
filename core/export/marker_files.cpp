#include <algorithm>
#include <cmath>

#include "core/export/pattern_files.h"

namespace flatcut {

std::vector<std::vector<Vec2>> marker_outlines(const PatternDrawing& drawing) {
  std::vector<std::vector<Vec2>> outlines(drawing.view.opened.pieces.size());
  for (std::size_t piece = 0; piece < outlines.size(); ++piece) {
    for (const auto& loop : drawing.cut_lines[piece]) {
      if (polygon_area(loop) > polygon_area(outlines[piece])) outlines[piece] = loop;
    }
  }
  for (std::size_t l = 0; l < drawing.loops.size(); ++l) {
    if (!drawing.cut_lines[drawing.loop_piece[l]].empty()) continue;
    std::vector<Vec2>& outline = outlines[drawing.loop_piece[l]];
    std::vector<Vec2> sew = drawing.sew_loop(l);
    if (polygon_area(sew) > polygon_area(outline)) outline = std::move(sew);
  }
  return outlines;
}

Marker nest_pattern(const PatternDrawing& drawing, const NestOptions& options) {
  return nest_on_strip(marker_outlines(drawing), options);
}

Vec2 MarkerPlacement::operator()(const Vec2& q) const {
  const double turn = piece.rotation * M_PI / 180.0, c = std::cos(turn), s = std::sin(turn);
  return {c * q[0] - s * q[1] + piece.offset[0], s * q[0] + c * q[1] + piece.offset[1]};
}

void write_marker_svg(std::ostream& out, const PatternDrawing& drawing, const Marker& marker) {
  const PatternView& pattern = drawing.view;
  const double margin = 0.02 * std::max(marker.width, marker.length);
  const double width = marker.length + 2 * margin, height = marker.width + 2 * margin;
  const bool svg_unit = pattern.units == "mm" || pattern.units == "cm" || pattern.units == "in";
  const std::string unit = svg_unit ? pattern.units : "";
  // The strip's length along x, its width down y: the nesting's (u, v) drawn at (v, u), which in SVG's
  // downward y is a quarter turn, no mirror.
  const auto x = [&](const Vec2& q) { return pattern_number(q[1] + margin); };
  const auto y = [&](const Vec2& q) { return pattern_number(q[0] + margin); };
  const double stroke = 0.002 * std::max(width, height);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << pattern_number(width) << unit << "\" height=\""
      << pattern_number(height) << unit << "\" viewBox=\"0 0 " << pattern_number(width) << ' ' << pattern_number(height) << "\">\n"
      << "<title>flatcut marker, true scale, units " << xml_escaped(pattern.units) << ": " << pattern_number(marker.width)
      << " wide, " << pattern_number(marker.length) << " long, utilisation " << pattern_number(marker.utilisation) << "</title>\n"
      << "<rect id=\"strip\" x=\"" << pattern_number(margin) << "\" y=\"" << pattern_number(margin) << "\" width=\""
      << pattern_number(marker.length) << "\" height=\"" << pattern_number(marker.width)
      << "\" fill=\"none\" stroke=\"blue\" stroke-width=\"" << pattern_number(stroke) << "\"/>\n"
      << "<g id=\"pieces\" fill=\"none\" stroke=\"black\" stroke-width=\"" << pattern_number(stroke) << "\">\n";
  const auto outlines = marker_outlines(drawing);
  for (std::size_t piece = 0; piece < marker.pieces.size() && piece < outlines.size(); ++piece) {
    const MarkerPlacement place{marker.pieces[piece]};
    out << "<path data-piece=\"" << piece << "\" d=\"";
    for (std::size_t i = 0; i < outlines[piece].size(); ++i) {
      const Vec2 q = place(outlines[piece][i]);
      out << (i == 0 ? "M" : " L") << x(q) << ' ' << y(q);
    }
    out << " Z\"/>\n";
  }
  out << "</g>\n<g id=\"labels\" font-family=\"sans-serif\" text-anchor=\"middle\" fill=\"black\">\n";
  for (std::size_t piece = 0; piece < marker.pieces.size() && piece < drawing.labels.size(); ++piece) {
    const Vec2 at = MarkerPlacement{marker.pieces[piece]}(drawing.labels[piece].at);
    out << "<text data-piece=\"" << piece << "\" x=\"" << x(at) << "\" y=\"" << y(at) << "\" font-size=\""
        << pattern_number(drawing.labels[piece].height) << "\">" << xml_escaped(drawing.labels[piece].lines[0]) << "</text>\n";
  }
  out << "</g>\n</svg>\n";
}

}  // namespace flatcut
