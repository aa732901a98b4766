#include "core/export/pattern_files.h"

#include "core/export/seam_allowance.h"
#include "core/pattern/seam_notches.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <charconv>
#include <vector>

namespace flatcut {
namespace {

// A boundary edge of the opened mesh, as opened vertex ids, and whether it is a seam (not the
// surface's own boundary).
struct OutlineEdge {
  std::uint32_t from, to;
  bool seam;
};

struct Outline {
  std::vector<std::vector<std::uint32_t>> loops;  // closed loops of opened vertices, per piece order
  std::vector<std::uint32_t> loop_piece;
  std::vector<OutlineEdge> edges;
};

Outline outline_of(const PatternView& pattern) {
  const TriMesh& mesh = pattern.opened.topology;
  const MeshGraph& graph = pattern.graph;
  auto is_seam = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t edge = graph.edge_between(pattern.opened.source_vertex[a], pattern.opened.source_vertex[b]);
    return edge != no_edge && pattern.cut.seam_edge[edge];
  };
  Outline outline;
  std::vector<bool> seen(mesh.n_halfedges(), false);
  for (auto h : mesh.halfedges()) {
    if (!h.is_boundary() || seen[static_cast<std::size_t>(h.idx())]) continue;
    outline.loops.emplace_back();
    outline.loop_piece.push_back(pattern.opened.piece[static_cast<std::size_t>(h.opp().face().idx())]);
    for (auto walk = h; !seen[static_cast<std::size_t>(walk.idx())]; walk = walk.next()) {
      seen[static_cast<std::size_t>(walk.idx())] = true;
      const auto a = static_cast<std::uint32_t>(walk.from().idx()), b = static_cast<std::uint32_t>(walk.to().idx());
      outline.loops.back().push_back(a);
      outline.edges.push_back({a, b, is_seam(a, b)});
    }
  }
  return outline;
}

// Per piece, its cut line: the sew loops offset by the seam allowance (none without one).
std::vector<std::vector<std::vector<Vec2>>> cut_lines_of(const PatternView& pattern, const Outline& outline) {
  std::vector<std::vector<std::vector<Vec2>>> cut_lines(pattern.opened.pieces.size());
  if (!(pattern.seam_allowance > 0.0)) return cut_lines;
  std::vector<std::vector<std::vector<Vec2>>> sew_loops(pattern.opened.pieces.size());
  for (std::size_t l = 0; l < outline.loops.size(); ++l) {
    std::vector<Vec2>& loop = sew_loops[outline.loop_piece[l]].emplace_back();
    for (std::uint32_t v : outline.loops[l]) loop.push_back(pattern.uv[v]);
  }
  for (std::size_t piece = 0; piece < sew_loops.size(); ++piece) {
    cut_lines[piece] = cut_line(sew_loops[piece], {.width = pattern.seam_allowance});
  }
  return cut_lines;
}

// The notch marks, each from its point on the sew line out half a seam allowance; none without one.
std::vector<std::array<Vec2, 2>> notch_marks(const PatternView& pattern) {
  std::vector<std::array<Vec2, 2>> marks;
  if (!(pattern.seam_allowance > 0.0)) return marks;
  const double length = pattern.seam_allowance / 2;
  for (const SeamNotches& seam : seam_notches(pattern.graph, pattern.cut, pattern.opened, pattern.uv, pattern.notch_spacing)) {
    for (const SideNotches* side : {&seam.left, &seam.right}) {
      for (std::size_t i = 0; i < side->points.size(); ++i) {
        const Vec2& p = side->points[i];
        marks.push_back({p, Vec2{p[0] + length * side->outward[i][0], p[1] + length * side->outward[i][1]}});
      }
    }
  }
  return marks;
}

// A piece's label: its lines centred on `at`, each `height` tall.
struct PieceLabel {
  Vec2 at;
  double height;
  std::vector<std::string> lines;
};

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab{b[0] - a[0], b[1] - a[1]};
  const double squared = ab[0] * ab[0] + ab[1] * ab[1];
  const double t = squared > 0.0 ? std::clamp(((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / squared, 0.0, 1.0) : 0.0;
  return std::hypot(p[0] - a[0] - t * ab[0], p[1] - a[1] - t * ab[1]);
}

// Each piece's label where the piece is widest: of the centroids of its largest triangles (a
// sample, to stay linear in its outline), the one farthest from its outline; sized to fit there.
std::vector<PieceLabel> piece_labels(const PatternView& pattern, const Outline& outline) {
  constexpr std::size_t sampled_faces = 64;
  const std::size_t piece_count = pattern.opened.pieces.size();
  std::vector<std::vector<std::array<Vec2, 2>>> rims(piece_count);
  for (std::size_t l = 0; l < outline.loops.size(); ++l) {
    const auto& loop = outline.loops[l];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      rims[outline.loop_piece[l]].push_back({pattern.uv[loop[i]], pattern.uv[loop[(i + 1) % loop.size()]]});
    }
  }
  std::vector<std::vector<std::pair<double, Vec2>>> candidates(piece_count);  // (area, centroid)
  for (std::size_t f = 0; f < pattern.opened.faces.size(); ++f) {
    const auto& c = pattern.opened.faces[f];
    const Vec2 &a = pattern.uv[c[0]], &b = pattern.uv[c[1]], &d = pattern.uv[c[2]];
    const double area = std::abs((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0])) / 2;
    candidates[pattern.opened.piece[f]].push_back({area, {(a[0] + b[0] + d[0]) / 3, (a[1] + b[1] + d[1]) / 3}});
  }
  std::vector<PieceLabel> labels;
  for (std::size_t piece = 0; piece < piece_count; ++piece) {
    auto& mine = candidates[piece];
    const std::size_t kept = std::min(sampled_faces, mine.size());
    std::partial_sort(mine.begin(), mine.begin() + static_cast<std::ptrdiff_t>(kept), mine.end(),
                      [](const auto& x, const auto& y) { return x.first > y.first; });
    std::string name = "P";
    name += std::to_string(piece + 1);
    PieceLabel label{{0.0, 0.0}, 0.0, {std::move(name), "cut 1"}};
    if (!pattern.job.empty()) label.lines.push_back(pattern.job);
    label.lines.push_back(pattern.units);
    double widest = -1.0;
    for (std::size_t i = 0; i < kept; ++i) {
      double nearest = DBL_MAX;
      for (const auto& [a, b] : rims[piece]) nearest = std::min(nearest, distance_to_segment(mine[i].second, a, b));
      if (nearest > widest) widest = nearest, label.at = mine[i].second;
    }
    // The lines, 1.2 heights apart, within the circle of radius `widest` around the anchor.
    label.height = std::max(widest, 0.0) * 2 / (1.2 * static_cast<double>(label.lines.size()) + 1);
    labels.push_back(std::move(label));
  }
  return labels;
}

// Text for a DXF string: control characters (a newline would end the value) replaced.
std::string dxf_text(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return out;
}

// As printf's %.9g writes it (the standard defines to_chars' general form so), without printf's cost.
std::string number(double value) {
  char text[32];
  return {text, std::to_chars(text, text + sizeof text, value, std::chars_format::general, 9).ptr};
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

namespace {

// `text` with XML's five special characters as entities, for element content and attribute values.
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

}  // namespace

void write_pattern_svg(std::ostream& out, const PatternView& pattern, bool strain_colours) {
  const Outline outline = outline_of(pattern);
  const auto cut_lines = cut_lines_of(pattern, outline);
  double min_x = DBL_MAX, min_y = DBL_MAX, max_x = -DBL_MAX, max_y = -DBL_MAX;
  auto take = [&](const Vec2& q) {
    min_x = std::min(min_x, q[0]), min_y = std::min(min_y, q[1]);
    max_x = std::max(max_x, q[0]), max_y = std::max(max_y, q[1]);
  };
  for (const Vec2& q : pattern.uv) take(q);
  for (const auto& piece : cut_lines) {
    for (const auto& loop : piece) std::for_each(loop.begin(), loop.end(), take);
  }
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
  if (pattern.seam_allowance > 0.0) {
    out << "<g id=\"cut-lines\" fill=\"none\" stroke=\"black\" stroke-width=\"" << number(stroke) << "\">\n";
    for (std::size_t piece = 0; piece < cut_lines.size(); ++piece) {
      for (const auto& loop : cut_lines[piece]) {
        out << "<path data-piece=\"" << piece << "\" d=\"";
        for (std::size_t i = 0; i < loop.size(); ++i) out << (i == 0 ? "M" : " L") << x(loop[i]) << ' ' << y(loop[i]);
        out << " Z\"/>\n";
      }
    }
    out << "</g>\n";
  }
  // The sew line: dashed inside a cut line, as patterns draw it.
  out << "<g id=\"outlines\" fill=\"none\" stroke=\"black\" stroke-width=\"" << number(stroke) << '"';
  if (pattern.seam_allowance > 0.0) out << " stroke-dasharray=\"" << number(4 * stroke) << ' ' << number(2 * stroke) << '"';
  out << ">\n";
  for (std::size_t l = 0; l < outline.loops.size(); ++l) {
    out << "<path data-piece=\"" << outline.loop_piece[l] << "\" d=\"";
    for (std::size_t i = 0; i < outline.loops[l].size(); ++i) {
      const Vec2& q = pattern.uv[outline.loops[l][i]];
      out << (i == 0 ? "M" : " L") << x(q) << ' ' << y(q);
    }
    out << " Z\"/>\n";
  }
  out << "</g>\n<g id=\"seams\" stroke=\"red\" stroke-width=\"" << number(stroke) << "\">\n";
  for (const OutlineEdge& e : outline.edges) {
    if (!e.seam) continue;
    out << "<line x1=\"" << x(pattern.uv[e.from]) << "\" y1=\"" << y(pattern.uv[e.from]) << "\" x2=\"" << x(pattern.uv[e.to])
        << "\" y2=\"" << y(pattern.uv[e.to]) << "\"/>\n";
  }
  out << "</g>\n";
  if (pattern.seam_allowance > 0.0) {
    out << "<g id=\"notches\" stroke=\"black\" stroke-width=\"" << number(stroke) << "\">\n";
    for (const auto& [from, to] : notch_marks(pattern)) {
      out << "<line x1=\"" << x(from) << "\" y1=\"" << y(from) << "\" x2=\"" << x(to) << "\" y2=\"" << y(to) << "\"/>\n";
    }
    out << "</g>\n";
  }
  out << "<g id=\"labels\" font-family=\"sans-serif\" text-anchor=\"middle\" fill=\"black\">\n";
  for (std::size_t piece = 0; const PieceLabel& label : piece_labels(pattern, outline)) {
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

void write_pattern_dxf(std::ostream& out, const PatternView& pattern) {
  auto pair = [&out](int code, const std::string& value) { out << code << '\n' << value << '\n'; };
  pair(0, "SECTION");
  pair(2, "HEADER");
  pair(9, "$ACADVER");
  pair(1, "AC1009");
  pair(0, "ENDSEC");
  pair(0, "SECTION");
  pair(2, "TABLES");
  pair(0, "TABLE");
  pair(2, "LAYER");
  pair(70, "5");
  for (const auto& [name, colour] : {std::pair{"OUTLINE", "7"}, std::pair{"SEAM", "1"}, std::pair{"CUT", "5"},
                                     std::pair{"NOTCH", "3"}, std::pair{"ANNOTATION", "7"}}) {
    pair(0, "LAYER");
    pair(2, name);
    pair(70, "0");
    pair(62, colour);
    pair(6, "CONTINUOUS");
  }
  pair(0, "ENDTAB");
  pair(0, "ENDSEC");
  pair(0, "SECTION");
  pair(2, "ENTITIES");
  auto closed_polyline = [&](const char* layer, std::size_t corners, auto corner) {
    pair(0, "POLYLINE");
    pair(8, layer);
    pair(66, "1");
    pair(70, "1");  // closed
    for (std::size_t i = 0; i < corners; ++i) {
      const Vec2& q = corner(i);
      pair(0, "VERTEX");
      pair(8, layer);
      pair(10, number(q[0]));
      pair(20, number(q[1]));
    }
    pair(0, "SEQEND");
    pair(8, layer);
  };
  const Outline outline = outline_of(pattern);
  for (const auto& loop : outline.loops) {
    closed_polyline("OUTLINE", loop.size(), [&](std::size_t i) -> const Vec2& { return pattern.uv[loop[i]]; });
  }
  for (const auto& piece : cut_lines_of(pattern, outline)) {
    for (const auto& loop : piece) closed_polyline("CUT", loop.size(), [&](std::size_t i) -> const Vec2& { return loop[i]; });
  }
  for (const OutlineEdge& e : outline.edges) {
    if (!e.seam) continue;
    pair(0, "LINE");
    pair(8, "SEAM");
    pair(10, number(pattern.uv[e.from][0]));
    pair(20, number(pattern.uv[e.from][1]));
    pair(11, number(pattern.uv[e.to][0]));
    pair(21, number(pattern.uv[e.to][1]));
  }
  for (const auto& [from, to] : notch_marks(pattern)) {
    pair(0, "LINE");
    pair(8, "NOTCH");
    pair(10, number(from[0]));
    pair(20, number(from[1]));
    pair(11, number(to[0]));
    pair(21, number(to[1]));
  }
  for (const PieceLabel& label : piece_labels(pattern, outline)) {
    for (std::size_t i = 0; i < label.lines.size(); ++i) {
      const double line_y = label.at[1] + 0.6 * label.height * static_cast<double>(label.lines.size() - 1) - 1.2 * label.height * static_cast<double>(i);
      pair(0, "TEXT");
      pair(8, "ANNOTATION");
      pair(10, number(label.at[0]));
      pair(20, number(line_y));
      pair(40, number(label.height));
      pair(1, dxf_text(label.lines[i]));
      pair(72, "1");  // centred on the alignment point
      pair(73, "2");  // on its middle
      pair(11, number(label.at[0]));
      pair(21, number(line_y));
    }
  }
  pair(0, "ENDSEC");
  pair(0, "EOF");
}

}  // namespace flatcut
