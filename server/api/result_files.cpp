#include "server/api/result_files.h"

#include <sstream>

#include "core/export/pattern_files.h"
#include "document/result_json.h"
#include "server/proto/result_proto.h"

namespace flatcut::api {

jobs::ResultFiles render_result_files(const FlattenJobResult& result, const document::JobSettings& settings,
                                      const std::string& job) {
  jobs::ResultFiles files;
  const nlohmann::json document = flatten_result_json(result, settings);
  files["json"] = document.dump();
  files["pb"] = proto::encode_result(document);
  const PatternView pattern{result.cut.graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv,
                            result.metrics, settings.units, document::seam_allowance(settings),
                            document::notch_spacing(settings), job};
  const PatternDrawing drawing(pattern);
  std::ostringstream svg, obj, dxf;
  write_pattern_svg(svg, drawing, true);
  write_pattern_obj(obj, pattern);
  write_pattern_dxf(dxf, drawing);
  files["svg"] = svg.str();
  files["obj"] = obj.str();
  files["dxf"] = dxf.str();
  return files;
}

const char* media_type_of_kind(const std::string& kind) {
  if (kind == "json") return "application/json";
  if (kind == "pb") return "application/x-protobuf";
  if (kind == "svg") return "image/svg+xml";
  if (kind == "obj") return "model/obj";
  if (kind == "dxf") return "image/vnd.dxf";
  return "application/octet-stream";
}

std::optional<std::string> kind_of_name(const std::string& name) {
  if (name == "json" || name == "svg" || name == "obj" || name == "dxf") return name;
  if (name == "protobuf" || name == "pb") return "pb";
  return std::nullopt;
}

std::optional<std::string> kind_of_media_type(const std::string& type) {
  if (type == "application/json" || type == "application/*" || type == "*/*") return "json";
  if (type == "application/x-protobuf" || type == "application/protobuf") return "pb";
  if (type == "image/svg+xml") return "svg";
  if (type == "model/obj") return "obj";
  if (type == "image/vnd.dxf" || type == "application/dxf") return "dxf";
  return std::nullopt;
}

}  // namespace flatcut::api
