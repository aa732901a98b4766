#include "server/api/result_files.h"

#include <optional>
#include <sstream>

#include "core/export/pattern_files.h"
#include "core/export/pattern_print.h"
#include "document/result_json.h"
#include "server/proto/result_proto.h"

namespace flatcut::api {

jobs::ResultFiles render_result_files(const FlattenJobResult& result, const document::JobSettings& settings,
                                      const std::string& job) {
  jobs::ResultFiles files;
  const PatternView pattern{result.cut.graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv,
                            result.metrics, settings.units, document::seam_allowance(settings),
                            document::notch_spacing(settings), job};
  const PatternDrawing drawing(pattern);
  const std::optional<Marker> marker =
      settings.nest_width > 0.0 ? std::optional(nest_pattern(drawing, document::nest_options(settings))) : std::nullopt;
  const nlohmann::json document = marker ? flatten_result_json(result, settings, *marker) : flatten_result_json(result, settings);
  files["json"] = document.dump();
  files["pb"] = proto::encode_result(document);
  if (marker) {
    std::ostringstream marker_svg, marker_dxf;
    write_marker_svg(marker_svg, drawing, *marker);
    write_marker_dxf(marker_dxf, drawing, *marker);
    files["marker-svg"] = marker_svg.str();
    files["marker-dxf"] = marker_dxf.str();
  }
  std::ostringstream svg, obj, dxf, dxf_aama, pdf;
  write_pattern_svg(svg, drawing, true);
  write_pattern_obj(obj, pattern);
  write_pattern_dxf(dxf, drawing);
  write_pattern_dxf_aama(dxf_aama, drawing);
  if (settings.paper) write_pattern_pdf(pdf, drawing, document::print_options(settings));
  files["svg"] = svg.str();
  files["obj"] = obj.str();
  files["dxf"] = dxf.str();
  files["dxf-aama"] = dxf_aama.str();
  if (settings.paper) files["pdf"] = pdf.str();
  return files;
}

namespace {

// Every result format: its ?format= name, the stored kind and the media type answered. Accept picks a
// format by its media type: the first of the table that has it (the plain DXF for image/vnd.dxf).
struct ResultFormat {
  const char* name;
  const char* kind;
  const char* media_type;
};
constexpr ResultFormat result_formats[] = {
    {"json", "json", "application/json"}, {"protobuf", "pb", "application/x-protobuf"},
    {"svg", "svg", "image/svg+xml"},      {"obj", "obj", "model/obj"},
    {"dxf", "dxf", "image/vnd.dxf"},      {"dxf-aama", "dxf-aama", "image/vnd.dxf"},
    {"pdf", "pdf", "application/pdf"},         {"marker-svg", "marker-svg", "image/svg+xml"},
    {"marker-dxf", "marker-dxf", "image/vnd.dxf"},
};

}  // namespace

const char* media_type_of_kind(const std::string& kind) {
  for (const ResultFormat& format : result_formats) {
    if (kind == format.kind) return format.media_type;
  }
  return "application/octet-stream";
}

std::optional<std::string> kind_of_name(const std::string& name) {
  if (name == "pb") return "pb";
  for (const ResultFormat& format : result_formats) {
    if (name == format.name) return format.kind;
  }
  return std::nullopt;
}

std::string result_format_names() {
  std::string names;
  for (std::size_t i = 0; i < std::size(result_formats); ++i) {
    names += i == 0 ? "" : i + 1 == std::size(result_formats) ? " or " : ", ";
    names += result_formats[i].name;
  }
  return names;
}

std::optional<std::string> kind_of_media_type(const std::string& type) {
  if (type == "application/json" || type == "application/*" || type == "*/*") return "json";
  if (type == "application/x-protobuf" || type == "application/protobuf") return "pb";
  if (type == "image/svg+xml") return "svg";
  if (type == "model/obj") return "obj";
  if (type == "image/vnd.dxf" || type == "application/dxf") return "dxf";
  if (type == "application/pdf") return "pdf";
  return std::nullopt;
}

}  // namespace flatcut::api
