#include "core/export/pattern_files.h"

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/pattern/darts.h"

namespace flatcut {

std::string pattern_number(double value) {
  char text[32];
  return {text, std::to_chars(text, text + sizeof text, value, std::chars_format::general, 9).ptr};
}

namespace {

const auto number = pattern_number;

// The SVG's seam colours by reason, as the web viewer draws them (server/web/result_model.js), and
// darts apart, whatever cut made them: a sewer closes those.
struct SeamKind {
  const char* name;
  const char* label;
  const char* colour;
};
constexpr SeamKind seam_kinds[] = {
    {"user", "your seams", "#1f77b4"},        {"file", "the file's panels", "#2ca02c"},
    {"curvature", "curvature", "#ff7f0e"},    {"strain", "strain", "#d62728"},
    {"dart", "dart", "#e377c2"},              {"handle", "handle", "#8c564b"},
    {"closed_seed", "closed seed", "#9467bd"}, {"loop_join", "loop join", "#17becf"},
    {"flip", "flip", "#7f7f7f"},              {"overlap", "overlap split", "#bcbd22"},
};
constexpr std::size_t dart_kind = 4;

std::size_t kind_of(SeamReason reason) {
  const std::string_view name = to_string(reason);
  for (std::size_t k = 0; k < std::size(seam_kinds); ++k) {
    if (name == seam_kinds[k].name) return k;
  }
  return 0;
}

// Per mesh edge the kind (an index of seam_kinds) of the seam it is cut for: its seam's reason, or a
// dart for the run from a dart's apex to its mouth.
std::vector<std::size_t> seam_edge_kinds(const PatternView& pattern) {
  const MeshGraph& graph = pattern.graph;
  std::vector<std::size_t> kind(graph.edge_count(), 0);
  for (const Seam& seam : pattern.cut.seams) {
    for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) kind[graph.edge_between(seam.vertices[i], seam.vertices[i + 1])] = kind_of(seam.reason);
  }
  for (const Dart& dart : find_darts(graph, pattern.cut, pattern.opened, pattern.uv)) {
    std::vector<std::uint32_t> run = pattern.cut.seams[dart.seam].vertices;
    if (run.front() != dart.apex) std::reverse(run.begin(), run.end());
    for (std::size_t i = 0; i + 1 < run.size() && run[i] != dart.mouth; ++i) kind[graph.edge_between(run[i], run[i + 1])] = dart_kind;
  }
  return kind;
}

// The strain picture's colours, as the viewer's (strainColour in server/web/result_model.js): blue
// where an edge keeps its length, white at the bound, red from twice the bound up.
std::string strain_colour(double strain, double bound) {
  const double t = std::clamp(std::abs(strain) / (2.0 * bound), 0.0, 1.0);
  const auto channel = [](double c) { return std::to_string(static_cast<int>(std::lround(255.0 * c))); };
  if (t < 0.5) {
    const double s = t / 0.5;
    return "rgb(" + channel(0.2 + 0.8 * s) + ',' + channel(0.4 + 0.6 * s) + ",255)";
  }
  const double s = (t - 0.5) / 0.5;
  return "rgb(255," + channel(1.0 - 0.8 * s) + ',' + channel(1.0 - 0.8 * s) + ')';
}

std::string per_cent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %%", 100.0 * share);
  return text;
}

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
  const double width = max_x - min_x + 2 * margin, drawn_height = max_y - min_y + 2 * margin;
  // Below the pieces a legend: the seams' kinds that occur, and with strain colours their scale.
  const std::vector<std::size_t> edge_kind = seam_edge_kinds(pattern);
  const auto kind_at = [&](const OutlineEdge& e) {
    return edge_kind[pattern.graph.edge_between(pattern.opened.source_vertex[e.from], pattern.opened.source_vertex[e.to])];
  };
  std::vector<bool> kind_drawn(std::size(seam_kinds), false);
  for (const OutlineEdge& e : drawing.edges) {
    if (e.seam) kind_drawn[kind_at(e)] = true;
  }
  const double text = 0.025 * std::max(width, drawn_height);  // the legend's font size
  const auto text_width = [&](std::string_view label) { return 0.6 * text * static_cast<double>(label.size()); };
  struct LegendItem {
    std::size_t kind;
    double x, y;  // the swatch's left end, on the row's middle line
  };
  std::vector<LegendItem> items;
  double item_x = margin, row_y = drawn_height + text;
  for (std::size_t k = 0; k < kind_drawn.size(); ++k) {
    if (!kind_drawn[k]) continue;
    const double item_width = 3.0 * text + text_width(seam_kinds[k].label) + 1.5 * text;
    if (item_x > margin && item_x + item_width > width - margin) item_x = margin, row_y += 1.8 * text;
    items.push_back({k, item_x, row_y});
    item_x += item_width;
  }
  const double scale_y = items.empty() ? drawn_height + text : row_y + 1.8 * text;  // the strain scale's top
  const double height = strain_colours ? scale_y + 3.0 * text : items.empty() ? drawn_height : row_y + 1.2 * text;
  // SVG lengths take mm, cm, in; other units are written as user units.
  const bool svg_unit = pattern.units == "mm" || pattern.units == "cm" || pattern.units == "in";
  const std::string unit = svg_unit ? pattern.units : "";
  // y grows downwards in SVG: flip so the pattern reads as laid out.
  auto x = [&](const Vec2& q) { return number(q[0] - min_x + margin); };
  auto y = [&](const Vec2& q) { return number(max_y - q[1] + margin); };
  const double stroke = 0.002 * std::max(width, drawn_height);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << number(width) << unit << "\" height=\"" << number(height) << unit
      << "\" viewBox=\"0 0 " << number(width) << ' ' << number(height) << "\">\n"
      << "<title>flatcut pattern, true scale, units " << xml_escaped(pattern.units) << "</title>\n";
  if (strain_colours) {
    out << "<g id=\"strain\" stroke=\"none\">\n";
    for (std::size_t f = 0; f < pattern.opened.faces.size(); ++f) {
      const auto& c = pattern.opened.faces[f];
      out << "<polygon fill=\"" << strain_colour(pattern.metrics.face_max_strain[f], pattern.strain_bound) << "\" points=\"" << x(pattern.uv[c[0]]) << ',' << y(pattern.uv[c[0]])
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
  out << "</g>\n<g id=\"seams\" stroke-width=\"" << number(stroke) << "\">\n";
  for (std::size_t k = 0; k < kind_drawn.size(); ++k) {
    if (!kind_drawn[k]) continue;
    out << "<g data-reason=\"" << seam_kinds[k].name << "\" stroke=\"" << seam_kinds[k].colour << "\">\n";
    for (const OutlineEdge& e : drawing.edges) {
      if (!e.seam || kind_at(e) != k) continue;
      out << "<line x1=\"" << x(pattern.uv[e.from]) << "\" y1=\"" << y(pattern.uv[e.from]) << "\" x2=\"" << x(pattern.uv[e.to])
          << "\" y2=\"" << y(pattern.uv[e.to]) << "\"/>\n";
    }
    out << "</g>\n";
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
  out << "</g>\n";
  if (!items.empty() || strain_colours) {
    out << "<g id=\"legend\" font-family=\"sans-serif\" font-size=\"" << number(text) << "\" fill=\"black\">\n";
    for (const LegendItem& item : items) {
      const SeamKind& kind = seam_kinds[item.kind];
      out << "<line data-reason=\"" << kind.name << "\" x1=\"" << number(item.x) << "\" y1=\"" << number(item.y) << "\" x2=\""
          << number(item.x + 2.5 * text) << "\" y2=\"" << number(item.y) << "\" stroke=\"" << kind.colour << "\" stroke-width=\""
          << number(0.25 * text) << "\"/>\n<text x=\"" << number(item.x + 3.0 * text) << "\" y=\"" << number(item.y + 0.35 * text)
          << "\">" << kind.label << "</text>\n";
    }
    if (strain_colours) {
      // Eight steps from 0 to twice the bound, labelled in per cent at 0, the bound and twice it.
      constexpr int steps = 8;
      const double step_width = 3.0 * text, left = margin + text_width("edge strain") + text;
      out << "<text x=\"" << number(margin) << "\" y=\"" << number(scale_y + 0.8 * text) << "\">edge strain</text>\n";
      for (int i = 0; i < steps; ++i) {
        out << "<rect x=\"" << number(left + i * step_width) << "\" y=\"" << number(scale_y) << "\" width=\"" << number(step_width)
            << "\" height=\"" << number(text) << "\" fill=\"" << strain_colour(2.0 * pattern.strain_bound * (i + 0.5) / steps, pattern.strain_bound)
            << "\"/>\n";
      }
      for (const auto& [at, label] : {std::pair{0.0, per_cent(0.0)}, std::pair{0.5, per_cent(pattern.strain_bound) + " (bound)"},
                                      std::pair{1.0, per_cent(2.0 * pattern.strain_bound) + " and over"}}) {
        out << "<text text-anchor=\"" << (at == 0.0 ? "start" : at == 1.0 ? "end" : "middle") << "\" x=\"" << number(left + at * steps * step_width)
            << "\" y=\"" << number(scale_y + 2.2 * text) << "\">" << label << "</text>\n";
      }
    }
    out << "</g>\n";
  }
  out << "</svg>\n";
}

}  // namespace flatcut
