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

}  // namespace flatcut
