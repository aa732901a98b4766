#include "server/api/job_request.h"

#include <map>

#include "core/io/mesh_reader.h"
#include "server/api/array_envelope.h"
#include "server/api/base64.h"
#include "server/api/problem.h"
#include "server/api/strict_json.h"
#include "server/proto/job_request_proto.h"

namespace flatcut::api {

const char* const accepted_media_types =
    "application/json, application/x-protobuf, model/obj, model/stl, model/ply, model/off, application/octet-stream "
    "(with ?format=obj|off|ply|stl)";

namespace {

// The parameters of the table (document/job_parameters.h), as the API reports their faults: 400 for the
// wrong type or an unknown name, 422 out of range, the parameter named.
void apply_params(const nlohmann::json& params, ParsedJob& job) {
  try {
    document::apply_parameters(job.settings, params);
  } catch (const Error& error) {
    throw api_error(error);
  }
}

// A query value typed as its parameter wants it, so that one checker serves the query, JSON and protobuf.
nlohmann::json typed_query_value(const std::string& name, const std::string& value) {
  const document::Parameter* parameter = document::find_parameter(name);
  if (parameter == nullptr) throw ApiError(ErrorCode::unknown_parameter, "unknown parameter '" + name + "'", {{"parameter", name}});
  try {
    return document::parse_parameter_text(*parameter, value);
  } catch (const Error& error) {
    throw api_error(error);
  }
}

PolygonSoup read_file(std::string_view bytes, MeshFormat format, const ReadLimits& limits) {
  try {
    return read_mesh(bytes, format, limits);
  } catch (const Error& error) {
    throw api_error(error);
  }
}

MeshFormat named_format(const std::string& name, const char* where) {
  const auto format = parse_format(name);
  if (!format) throw ApiError(ErrorCode::unsupported_format, std::string(where) + " must be obj, off, ply or stl, not '" + name + "'");
  return *format;
}

PolygonSoup mesh_from_arrays(const nlohmann::json& mesh, const ReadLimits& limits) {
  const auto& vertices = mesh.at("vertices");
  const auto& faces = mesh.at("faces");
  if (!vertices.is_array()) throw ApiError(ErrorCode::invalid_mesh, "mesh.vertices must be an array of [x, y, z]");
  if (!faces.is_array()) throw ApiError(ErrorCode::invalid_mesh, "mesh.faces must be an array of vertex-number arrays");
  try {
    check_vertex_limit(vertices.size(), limits, "mesh.vertices");
    check_face_limit(faces.size(), limits, "mesh.faces");
  } catch (const Error& error) {
    throw api_error(error);
  }
  PolygonSoup soup;
  soup.positions.reserve(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const auto& p = vertices[v];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number()) {
      throw ApiError(ErrorCode::invalid_mesh, "mesh.vertices[" + std::to_string(v) + "] must be [x, y, z] with three numbers",
                     {{"vertex", v}});
    }
    soup.positions.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& face = faces[f];
    if (!face.is_array() || face.size() < 3) {
      throw ApiError(ErrorCode::invalid_mesh, "mesh.faces[" + std::to_string(f) + "] must list 3 or more vertex numbers", {{"face", f}});
    }
    try {
      check_face_size_limit(face.size(), limits, "mesh.faces[" + std::to_string(f) + "]");
    } catch (const Error& error) {
      throw api_error(error);
    }
    for (const auto& corner : face) {
      // nlohmann's get<> would wrap -1 and 2^64 silently; only unsigned integers below 2^63 pass.
      if (!corner.is_number_unsigned() || corner.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
        throw ApiError(ErrorCode::invalid_mesh, "mesh.faces[" + std::to_string(f) + "] has a corner that is not a vertex number: " + corner.dump(),
                       {{"face", f}});
      }
      soup.add_polygon_corner(static_cast<std::int64_t>(corner.get<std::uint64_t>()));
    }
    soup.close_polygon();
  }
  return soup;
}

ParsedJob from_json_envelope(const std::string& body, const ReadLimits& limits) {
  if (std::optional<ArrayEnvelope> arrays = read_array_envelope(body, limits)) {
    ParsedJob job;
    job.soup = std::move(arrays->soup);
    if (arrays->params) apply_params(*arrays->params, job);
    return job;
  }
  // Not the usual shape, or something in it is wrong: the document tree, to say what.
  const nlohmann::json envelope = parse_strict_json(body);
  if (!envelope.is_object()) throw ApiError(ErrorCode::invalid_envelope, "the body must be a JSON object {\"mesh\": ..., \"params\": ...}");
  for (const auto& [key, value] : envelope.items()) {
    if (key != "mesh" && key != "params") throw ApiError(ErrorCode::unknown_field, "unknown field '" + key + "'; expected mesh and params");
  }
  if (!envelope.contains("mesh") || !envelope["mesh"].is_object()) throw ApiError(ErrorCode::invalid_envelope, "the body needs a 'mesh' object");
  const nlohmann::json& mesh = envelope["mesh"];
  ParsedJob job;
  const bool arrays = mesh.contains("vertices") || mesh.contains("faces");
  const bool file = mesh.contains("format") || mesh.contains("data");
  for (const auto& [key, value] : mesh.items()) {
    if (key != "vertices" && key != "faces" && key != "format" && key != "data" && key != "encoding") {
      throw ApiError(ErrorCode::unknown_field, "unknown field 'mesh." + key + "'");
    }
  }
  if (arrays == file) {
    throw ApiError(ErrorCode::invalid_mesh, "mesh needs either vertices and faces, or format and data");
  }
  if (arrays) {
    if (!mesh.contains("vertices") || !mesh.contains("faces")) throw ApiError(ErrorCode::invalid_mesh, "mesh needs both vertices and faces");
    job.soup = mesh_from_arrays(mesh, limits);
  } else {
    if (!mesh.contains("format") || !mesh["format"].is_string() || !mesh.contains("data") || !mesh["data"].is_string()) {
      throw ApiError(ErrorCode::invalid_mesh, "mesh.format and mesh.data must both be strings");
    }
    const MeshFormat format = named_format(mesh["format"].get<std::string>(), "mesh.format");
    const std::string encoding = mesh.value("encoding", std::string("text"));
    const std::string& data = mesh["data"].get_ref<const std::string&>();
    if (encoding == "base64") {
      std::size_t bad = 0;
      const auto bytes = decode_base64(data, bad);
      if (!bytes) throw ApiError(ErrorCode::invalid_base64, "mesh.data is not base64 at character " + std::to_string(bad), {{"offset", bad}});
      job.soup = read_file(*bytes, format, limits);
    } else if (encoding == "text") {
      job.soup = read_file(data, format, limits);
    } else {
      throw ApiError(ErrorCode::invalid_mesh, "mesh.encoding must be text or base64");
    }
  }
  if (envelope.contains("params")) apply_params(envelope["params"], job);
  return job;
}

std::optional<MeshFormat> format_of_media_type(const std::string& type) {
  if (type == "model/obj" || type == "text/x-obj") return MeshFormat::obj;
  if (type == "model/stl" || type == "application/sla" || type == "model/x.stl-binary" || type == "model/x.stl-ascii") return MeshFormat::stl;
  if (type == "model/ply" || type == "application/ply") return MeshFormat::ply;
  if (type == "model/off" || type == "application/off") return MeshFormat::off;
  return std::nullopt;
}

ParsedJob parse_any_form(const jobs::JobInput& input, const ReadLimits& limits) {
  const std::string& type = input.content_type;
  std::map<std::string, std::string> query = input.query;
  if (type == "application/json") {
    if (!query.empty()) throw ApiError(ErrorCode::unexpected_query, "with a JSON body, give the parameters in its 'params' object");
    return from_json_envelope(input.body, limits);
  }
  ParsedJob job;
  if (type == "application/x-protobuf") {
    if (!query.empty()) throw ApiError(ErrorCode::unexpected_query, "with a protobuf body, give the parameters in its params message");
    proto::DecodedJobRequest request;
    try {
      request = proto::decode_job_request(input.body, limits);
    } catch (const Error& error) {
      throw api_error(error);
    }
    if (request.file_format) {
      job.soup = read_file(request.file_data, named_format(*request.file_format, "file.format"), limits);
    } else {
      job.soup = request.soup;
    }
    apply_params(request.params, job);
    return job;
  }
  std::optional<MeshFormat> format = format_of_media_type(type);
  if (type == "application/octet-stream") {
    const auto named = query.find("format");
    if (named == query.end()) throw ApiError(ErrorCode::format_required, "application/octet-stream needs ?format=obj|off|ply|stl");
    format = named_format(named->second, "the format parameter");
  }
  if (!format) {
    throw ApiError(ErrorCode::unsupported_media_type,
                   "Content-Type '" + type + "' is not accepted; send one of " + std::string(accepted_media_types),
                   {{"accepted", accepted_media_types}});
  }
  query.erase("format");
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : query) params[name] = typed_query_value(name, value);
  job.soup = read_file(input.body, *format, limits);
  apply_params(params, job);
  return job;
}

}  // namespace

ParsedJob parse_job_request(const jobs::JobInput& input, const ReadLimits& limits) {
  ParsedJob job = parse_any_form(input, limits);
  // The cleaned mesh (after triangulation and splitting) is held to the same caps as the file, both
  // when the request is checked and when the job runs.
  job.settings.options.cut.intake.limits = limits;
  return job;
}

}  // namespace flatcut::api
