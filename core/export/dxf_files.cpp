// The two DXF kinds, written with dxflib (QCAD's DXF library, Debian libdxflib-dev) as R12 (AC1009), the
// version every CAD and garment CAD tool reads.
#include <cmath>
#include <memory>
#include <sstream>

#include <dl_dxf.h>
#include <dl_writer_ascii.h>

#include "core/export/pattern_files.h"

namespace flatcut {
namespace {

// dxflib's writer, but into a stream: DL_WriterA writes only to a file it opens by name (given none
// here, so that it opens nothing) and every group code goes through these five.
class StreamWriter final : public DL_WriterA {
 public:
  explicit StreamWriter(std::ostream& out) : DL_WriterA("", DL_Codes::AC1009), out_(out) {}
  void dxfReal(int code, double value) const override { out_ << code << '\n' << pattern_number(value) << '\n'; }
  void dxfInt(int code, int value) const override { out_ << code << '\n' << value << '\n'; }
  void dxfHex(int code, int value) const override { out_ << code << '\n' << std::hex << std::uppercase << value << std::dec << '\n'; }
  void dxfString(int code, const char* value) const override { out_ << code << '\n' << value << '\n'; }
  void dxfString(int code, const std::string& value) const override { out_ << code << '\n' << value << '\n'; }

 private:
  std::ostream& out_;
};

// Text for a DXF string: control characters (a newline would end the value) replaced.
std::string dxf_text(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return out;
}

constexpr int by_layer = 256;

// Writes one file: the header, the layer table, the blocks `blocks` writes and the entities `entities`
// writes. layers: (name, colour) pairs.
template <typename Blocks, typename Entities>
void write_dxf(std::ostream& out, std::span<const std::pair<std::string, int>> layers, Blocks blocks, Entities entities) {
  DL_Dxf dxf;
  // DL_Dxf takes the version it writes from out(), the call that opens a file to write to; the
  // writer it returns is not used.
  std::unique_ptr<DL_WriterA>(dxf.out("/dev/null", DL_Codes::AC1009));
  StreamWriter writer(out);
  dxf.writeHeader(writer);
  writer.sectionEnd();
  writer.sectionTables();
  writer.tableLinetypes(1);
  dxf.writeLinetype(writer, DL_LinetypeData("CONTINUOUS", "Solid line", 0, 0, 0.0));
  writer.tableEnd();
  writer.tableLayers(static_cast<int>(layers.size()));
  for (const auto& [name, colour] : layers) {
    dxf.writeLayer(writer, DL_LayerData(name, 0), DL_Attributes("", colour, 0, "CONTINUOUS", 1.0));
  }
  writer.tableEnd();
  writer.sectionEnd();
  writer.sectionBlocks();
  blocks(dxf, writer);
  writer.sectionEnd();
  writer.sectionEntities();
  entities(dxf, writer);
  writer.sectionEnd();
  writer.dxfEOF();
}

DL_Attributes on(const std::string& layer) { return DL_Attributes(layer, by_layer, 0, "BYLAYER", 1.0); }

void closed_polyline(DL_Dxf& dxf, DL_WriterA& writer, const std::string& layer, std::span<const Vec2> corners, double scale = 1.0) {
  dxf.writePolyline(writer, DL_PolylineData(static_cast<int>(corners.size()), 0, 0, 1), on(layer));
  for (const Vec2& q : corners) dxf.writeVertex(writer, DL_VertexData(scale * q[0], scale * q[1]));
  dxf.writePolylineEnd(writer);
}

void line(DL_Dxf& dxf, DL_WriterA& writer, const std::string& layer, const Vec2& from, const Vec2& to, double scale = 1.0) {
  dxf.writeLine(writer, DL_LineData(scale * from[0], scale * from[1], 0.0, scale * to[0], scale * to[1], 0.0), on(layer));
}

// Text `height` tall centred on `at` (horizontal alignment 1, vertical 2: the middle).
void centred_text(DL_Dxf& dxf, DL_WriterA& writer, const std::string& layer, const Vec2& at, double height, std::string_view text) {
  dxf.writeText(writer, DL_TextData(at[0], at[1], 0.0, at[0], at[1], 0.0, height, 1.0, 0, 1, 2, dxf_text(text), "STANDARD", 0.0),
                on(layer));
}

// Text `height` tall starting at `at` (left, on its baseline).
void left_text(DL_Dxf& dxf, DL_WriterA& writer, const std::string& layer, const Vec2& at, double height, std::string_view text) {
  dxf.writeText(writer, DL_TextData(at[0], at[1], 0.0, at[0], at[1], 0.0, height, 1.0, 0, 0, 0, dxf_text(text), "STANDARD", 0.0),
                on(layer));
}

// A label's lines, 1.2 heights apart, centred on its point, scaled.
void label_lines(DL_Dxf& dxf, DL_WriterA& writer, const std::string& layer, const PieceLabel& label, double scale = 1.0) {
  const double height = scale * label.height;
  for (std::size_t i = 0; i < label.lines.size(); ++i) {
    const double y = scale * label.at[1] + 0.6 * height * static_cast<double>(label.lines.size() - 1) - 1.2 * height * static_cast<double>(i);
    centred_text(dxf, writer, layer, {scale * label.at[0], y}, height, label.lines[i]);
  }
}

}  // namespace

void write_pattern_dxf(std::ostream& out, const PatternDrawing& drawing) {
  const PatternView& pattern = drawing.view;
  const std::pair<std::string, int> layers[] = {{"OUTLINE", 7}, {"SEAM", 1}, {"CUT", 5}, {"NOTCH", 3}, {"ANNOTATION", 7}};
  write_dxf(out, layers, [](DL_Dxf&, DL_WriterA&) {}, [&](DL_Dxf& dxf, DL_WriterA& writer) {
    for (std::size_t l = 0; l < drawing.loops.size(); ++l) closed_polyline(dxf, writer, "OUTLINE", drawing.sew_loop(l));
    for (const auto& piece : drawing.cut_lines) {
      for (const auto& loop : piece) closed_polyline(dxf, writer, "CUT", loop);
    }
    for (const OutlineEdge& e : drawing.edges) {
      if (e.seam) line(dxf, writer, "SEAM", pattern.uv[e.from], pattern.uv[e.to]);
    }
    for (const auto& [from, to] : notch_marks(drawing)) line(dxf, writer, "NOTCH", from, to);
    for (const PieceLabel& label : drawing.labels) label_lines(dxf, writer, "ANNOTATION", label);
  });
}

namespace {

// The AAMA / ASTM D6673 layers flatcut writes (the standard numbers 23; the others carry grading,
// mirror, stripe and plaid lines, drill holes and notch shapes it has no data for).
const std::string boundary_layer = "1", turn_point_layer = "2", curve_point_layer = "3", notch_layer = "4",
                  grain_layer = "7", cutout_layer = "11", sew_layer = "14", annotation_layer = "15";

// A polyline corner turning more than this is a turn point (layer 2), where a reader must keep the
// corner; the others are curve points (layer 3), where it may smooth the outline through.
const double turn_point_angle = 30.0 * M_PI / 180.0;

void corner_points(DL_Dxf& dxf, DL_WriterA& writer, std::span<const Vec2> loop, double scale) {
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 &before = loop[(i + n - 1) % n], &at = loop[i], &after = loop[(i + 1) % n];
    const double turn = std::abs(std::remainder(std::atan2(after[1] - at[1], after[0] - at[0]) -
                                                    std::atan2(at[1] - before[1], at[0] - before[0]),
                                                2 * M_PI));
    dxf.writePoint(writer, DL_PointData(scale * at[0], scale * at[1]), on(turn > turn_point_angle ? turn_point_layer : curve_point_layer));
  }
}

}  // namespace

void write_pattern_dxf_aama(std::ostream& out, const PatternDrawing& drawing) {
  const PatternView& pattern = drawing.view;
  // The standard's units: millimetres (METRIC) or inches (ENGLISH); any other unit is written as it is.
  const bool metric = millimetres_per_unit(pattern.units) && pattern.units != "in";
  const double scale = metric ? *millimetres_per_unit(pattern.units) : 1.0;
  const std::string units = metric ? "METRIC" : pattern.units == "in" ? "ENGLISH" : pattern.units;
  // Without an allowance the boundary is the sew line, and a notch is a slit 3 mm (1/8 in) into it.
  const double bare_notch_depth = pattern.units == "in" ? 0.125 : 3.0 / scale;
  const std::pair<std::string, int> layers[] = {{boundary_layer, 7}, {turn_point_layer, 2},  {curve_point_layer, 3},
                                                {notch_layer, 1},    {grain_layer, 4},       {cutout_layer, 5},
                                                {sew_layer, 6},      {annotation_layer, 7}};
  const std::size_t piece_count = pattern.opened.pieces.size();
  std::vector<std::vector<std::size_t>> loops_of(piece_count);
  for (std::size_t l = 0; l < drawing.loops.size(); ++l) loops_of[drawing.loop_piece[l]].push_back(l);
  write_dxf(out, layers, [&](DL_Dxf& dxf, DL_WriterA& writer) {
    for (std::size_t piece = 0; piece < piece_count; ++piece) {
      const std::string name = drawing.piece_name(piece);
      dxf.writeBlock(writer, DL_BlockData(name, 0, 0.0, 0.0, 0.0));
      // The boundary is what is cut: the cut line with an allowance, else the sew line.
      std::vector<std::vector<Vec2>> boundary = drawing.cut_lines[piece];
      if (!drawing.has_allowance) {
        for (std::size_t l : loops_of[piece]) boundary.push_back(drawing.sew_loop(l));
      }
      for (std::size_t k = 0; k < boundary.size(); ++k) {
        closed_polyline(dxf, writer, k == 0 ? boundary_layer : cutout_layer, boundary[k], scale);
        corner_points(dxf, writer, boundary[k], scale);
      }
      if (drawing.has_allowance) {
        for (std::size_t l : loops_of[piece]) {
          const std::vector<Vec2> sew = drawing.sew_loop(l);
          closed_polyline(dxf, writer, sew_layer, sew, scale);
          corner_points(dxf, writer, sew, scale);
        }
      }
      // A notch is a slit from the boundary into the piece, square to the seam there.
      for (const Notch& notch : drawing.notches) {
        if (notch.piece != piece) continue;
        const double from = notch.allowance, to = from - (notch.allowance > 0.0 ? notch.allowance / 2 : bare_notch_depth);
        line(dxf, writer, notch_layer, {notch.at[0] + from * notch.outward[0], notch.at[1] + from * notch.outward[1]},
             {notch.at[0] + to * notch.outward[0], notch.at[1] + to * notch.outward[1]}, scale);
      }
      line(dxf, writer, grain_layer, drawing.grain_lines[piece][0], drawing.grain_lines[piece][1], scale);
      // The piece system text, under the grain line, and the label as annotation.
      const PieceLabel& label = drawing.labels[piece];
      const double text_height = scale * label.height / 2;
      const Vec2 text_at{scale * label.at[0], scale * label.at[1] - 0.6 * scale * label.height * static_cast<double>(label.lines.size()) - text_height};
      left_text(dxf, writer, boundary_layer, text_at, text_height, "Piece Name: " + name);
      left_text(dxf, writer, boundary_layer, {text_at[0], text_at[1] - 1.5 * text_height}, text_height, "Quantity: 1");
      label_lines(dxf, writer, annotation_layer, label, scale);
      dxf.writeEndBlock(writer, name);
    }
  }, [&](DL_Dxf& dxf, DL_WriterA& writer) {
    for (std::size_t piece = 0; piece < piece_count; ++piece) {
      dxf.writeInsert(writer, DL_InsertData(drawing.piece_name(piece), 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 1, 1, 0.0, 0.0),
                      on(boundary_layer));
    }
    // The style system text, below the pattern.
    const double height = std::max(scale * (drawing.high[1] - drawing.low[1]) / 100, 1e-9);
    Vec2 at{scale * drawing.low[0], scale * drawing.low[1] - 2 * height};
    for (const std::string& text : {"Style Name: " + (pattern.job.empty() ? std::string("flatcut") : pattern.job),
                                    std::string("Author: flatcut"), "Units: " + units}) {
      left_text(dxf, writer, boundary_layer, at, height, text);
      at[1] -= 1.5 * height;
    }
  });
}

void write_marker_dxf(std::ostream& out, const PatternDrawing& drawing, const Marker& marker) {
  const std::pair<std::string, int> layers[] = {{"STRIP", 5}, {"CUT", 7}, {"ANNOTATION", 7}};
  // As the SVG: the strip's length along x, its width along y, the pieces given the same quarter turn.
  const auto on_strip = [](const Vec2& q) { return Vec2{q[1], -q[0]}; };
  write_dxf(out, layers, [](DL_Dxf&, DL_WriterA&) {}, [&](DL_Dxf& dxf, DL_WriterA& writer) {
    const std::vector<Vec2> strip{on_strip({0.0, 0.0}), on_strip({0.0, marker.length}), on_strip({marker.width, marker.length}),
                                  on_strip({marker.width, 0.0})};
    closed_polyline(dxf, writer, "STRIP", strip);
    const auto outlines = marker_outlines(drawing);
    for (std::size_t piece = 0; piece < marker.pieces.size() && piece < outlines.size(); ++piece) {
      const MarkerPlacement place{marker.pieces[piece]};
      std::vector<Vec2> placed;
      for (const Vec2& q : outlines[piece]) placed.push_back(on_strip(place(q)));
      closed_polyline(dxf, writer, "CUT", placed);
      const PieceLabel& label = drawing.labels[piece];
      centred_text(dxf, writer, "ANNOTATION", on_strip(place(label.at)), label.height, label.lines[0]);
    }
  });
}

}  // namespace flatcut
