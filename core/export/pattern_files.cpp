#include "core/export/pattern_files.h"

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <vector>

namespace flatcut {

std::string pattern_number(double value) {
  char text[32];
  return {text, std::to_chars(text, text + sizeof text, value, std::chars_format::general, 9).ptr};
}

namespace {

const auto number = pattern_number;

}  // namespace

void write_pattern_obj(std::ostream& out, const PatternView& pattern) {
  out << "# flatcut pattern: 3D positions, vt at true scale in " << pattern.units << ", one group per piece\n";
  for (const Vec3& p : pattern.positions) out << "v " << number(p[0]) << ' ' << number(p[1]) << ' ' << number(p[2]) << '\n';
  for (const Vec2& q : pattern.uv) out << "vt " << number(q[0]) << ' ' << number(q[1]) << '\n';
  for (std::size_t piece = 0; piece < pattern.opened.pieces.size(); ++piece) {
    out << "g piece_" << piece << '\n';
    for (std::size_t f = 0; f < pattern.opened.faces.size(); ++f) {
      if (pattern.opened.piece[f] != piece) continue;
      out << 'f';
      for (std::uint32_t v : pattern.opened.faces[f]) out << ' ' << v + 1 << '/' << v + 1;
      out << '\n';
    }
  }
}

std::string xml_escaped(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}


void write_pattern_svg(std::ostream& out, const PatternDrawing& drawing, bool strain_colours) {
  const PatternView& pattern = drawing.view;
  const double min_x = drawing.low[0], min_y = drawing.low[1], max_x = drawing.high[0], max_y = drawing.high[1];
  const double margin = 0.02 * std::max(max_x - min_x, max_y - min_y);
  const double width = max_x - min_x + 2 * margin, height = max_y - min_y + 2 * margin;
  // SVG lengths take mm, cm, in; other units are written as user units.
  const bool svg_unit = pattern.units == "mm" || pattern.units == "cm" || pattern.units == "in";
  const std::string unit = svg_unit ? pattern.units : "";
  // y grows downwards in SVG: flip so the pattern reads as laid out.
  auto x = [&](const Vec2& q) { return number(q[0] - min_x + margin); };
  auto y = [&](const Vec2& q) { return number(max_y - q[1] + margin); };
  const double stroke = 0.002 * std::max(width, height);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << number(width) << unit << "\" height=\"" << number(height) << unit
      << "\" viewBox=\"0 0 " << number(width) << ' ' << number(height) << "\">\n"
      << "<title>flatcut pattern, true scale, units " << xml_escaped(pattern.units) << "</title>\n";
  if (strain_colours) {
    const double worst = std::max(pattern.metrics.max_edge_strain, 1e-300);
    out << "<g id=\"strain\" stroke=\"none\">\n";
    for (std::size_t f = 0; f < pattern.opened.faces.size(); ++f) {
      const auto& c = pattern.opened.faces[f];
      const int shade = 255 - static_cast<int>(std::clamp(pattern.metrics.face_max_strain[f] / worst, 0.0, 1.0) * 255);
      out << "<polygon fill=\"rgb(255," << shade << ',' << shade << ")\" points=\"" << x(pattern.uv[c[0]]) << ',' << y(pattern.uv[c[0]])
          << ' ' << x(pattern.uv[c[1]]) << ',' << y(pattern.uv[c[1]]) << ' ' << x(pattern.uv[c[2]]) << ',' << y(pattern.uv[c[2]]) << "\"/>\n";
    }
    out << "</g>\n";
  }
  if (drawing.has_allowance) {
    out << "<g id=\"cut-lines\" fill=\"none\" stroke=\"black\" stroke-width=\"" << number(stroke) << "\">\n";
    for (std::size_t piece = 0; piece < drawing.cut_lines.size(); ++piece) {
      for (const auto& loop : drawing.cut_lines[piece]) {
        out << "<path data-piece=\"" << piece << "\" d=\"";
        for (std::size_t i = 0; i < loop.size(); ++i) out << (i == 0 ? "M" : " L") << x(loop[i]) << ' ' << y(loop[i]);
        out << " Z\"/>\n";
      }
    }
    out << "</g>\n";
  }
  // The sew line: dashed inside a cut line, as patterns draw it.
  out << "<g id=\"outlines\" fill=\"none\" stroke=\"black\" stroke-width=\"" << number(stroke) << '"';
  if (drawing.has_allowance) out << " stroke-dasharray=\"" << number(4 * stroke) << ' ' << number(2 * stroke) << '"';
  out << ">\n";
  for (std::size_t l = 0; l < drawing.loops.size(); ++l) {
    out << "<path data-piece=\"" << drawing.loop_piece[l] << "\" d=\"";
    for (std::size_t i = 0; i < drawing.loops[l].size(); ++i) {
      const Vec2& q = pattern.uv[drawing.loops[l][i]];
      out << (i == 0 ? "M" : " L") << x(q) << ' ' << y(q);
    }
    out << " Z\"/>\n";
  }
  out << "</g>\n<g id=\"seams\" stroke=\"red\" stroke-width=\"" << number(stroke) << "\">\n";
  for (const OutlineEdge& e : drawing.edges) {
    if (!e.seam) continue;
    out << "<line x1=\"" << x(pattern.uv[e.from]) << "\" y1=\"" << y(pattern.uv[e.from]) << "\" x2=\"" << x(pattern.uv[e.to])
        << "\" y2=\"" << y(pattern.uv[e.to]) << "\"/>\n";
  }
  out << "</g>\n";
  if (drawing.has_allowance) {
    out << "<g id=\"notches\" stroke=\"black\" stroke-width=\"" << number(stroke) << "\">\n";
    for (const auto& [from, to] : notch_marks(drawing)) {
      out << "<line x1=\"" << x(from) << "\" y1=\"" << y(from) << "\" x2=\"" << x(to) << "\" y2=\"" << y(to) << "\"/>\n";
    }
    out << "</g>\n";
  }
  out << "<g id=\"labels\" font-family=\"sans-serif\" text-anchor=\"middle\" fill=\"black\">\n";
  for (std::size_t piece = 0; const PieceLabel& label : drawing.labels) {
    const double first = -0.6 * label.height * static_cast<double>(label.lines.size() - 1) + 0.35 * label.height;
    out << "<text data-piece=\"" << piece++ << "\" x=\"" << x(label.at) << "\" y=\"" << y(label.at) << "\" font-size=\""
        << number(label.height) << "\">";
    for (std::size_t i = 0; i < label.lines.size(); ++i) {
      out << "<tspan x=\"" << x(label.at) << "\" dy=\"" << number(i == 0 ? first : 1.2 * label.height) << "\">"
          << xml_escaped(label.lines[i]) << "</tspan>";
    }
    out << "</text>\n";
  }
  out << "</g>\n</svg>\n";
}

}  // namespace flatcut
