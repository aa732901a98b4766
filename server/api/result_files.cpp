#include "server/api/result_files.h"

#include <optional>
#include <sstream>

#include "core/export/pattern_files.h"
#include "core/export/pattern_print.h"
#include "document/result_json.h"
#include "document/stored_pattern.h"
#include "server/api/job_request.h"
#include "server/proto/result_proto.h"

namespace flatcut::api {

jobs::ResultFiles render_result_document(const FlattenJobResult& result, const document::JobSettings& settings,
                                         const std::string& job) {
  std::optional<Marker> marker;
  if (settings.nest_width > 0.0) {
    marker = nest_pattern(PatternDrawing(document::pattern_view(settings, result, job)), document::nest_options(settings));
  }
  const nlohmann::json document = marker ? flatten_result_json(result, settings, *marker) : flatten_result_json(result, settings);
  return {{"json", document.dump()}, {"pb", proto::encode_result(document)}};
}

bool is_document_kind(const std::string& kind) { return kind == "json" || kind == "pb"; }

std::optional<std::string> render_pattern_file(const std::string& kind, const jobs::JobInput& input, const std::string& document,
                                               const ReadLimits& limits, const std::string& job) {
  const ParsedJob parsed = parse_job_request(input, limits);
  const document::StoredPattern stored = document::stored_pattern(parsed.soup, parsed.settings, nlohmann::json::parse(document));
  const PatternView pattern = stored.view(parsed.settings, job);
  std::ostringstream out;
  if (kind == "obj") {
    write_pattern_obj(out, pattern);
    return out.str();
  }
  const PatternDrawing drawing(pattern);
  if (kind == "svg") {
    write_pattern_svg(out, drawing, true);
  } else if (kind == "dxf") {
    write_pattern_dxf(out, drawing);
  } else if (kind == "dxf-aama") {
    write_pattern_dxf_aama(out, drawing);
  } else if (kind == "pdf") {
    write_pattern_pdf(out, drawing, document::print_options(parsed.settings));
  } else if (kind == "marker-svg" || kind == "marker-dxf") {
    if (!stored.marker) return std::nullopt;
    if (kind == "marker-svg") write_marker_svg(out, drawing, *stored.marker);
    if (kind == "marker-dxf") write_marker_dxf(out, drawing, *stored.marker);
  } else {
    return std::nullopt;
  }
  return out.str();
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
