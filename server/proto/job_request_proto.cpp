#include "server/proto/job_request_proto.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/stubs/logging.h>
#include <google/protobuf/util/json_util.h>

#include <cmath>

#include "core/errors.h"
#include "flatcut.pb.h"

namespace flatcut::proto {

// The limits are checked as the readers check them (read_limits.h), so that a protobuf request is
// refused exactly as the same mesh in JSON or as a file.
DecodedJobRequest decode_job_request(std::string_view bytes, const ReadLimits& limits) {
  // libprotobuf writes a text line to stderr for each bad string field of a hostile body (invalid UTF-8),
  // which would break flatcutd's JSON-lines log; the refusal below says what is wrong. Silenced once,
  // process-wide: this codec is the process's only protobuf parser.
  [[maybe_unused]] static google::protobuf::LogHandler* const previous_handler = google::protobuf::SetLogHandler(nullptr);
  check_byte_limit(bytes.size(), limits);
  google::protobuf::io::CodedInputStream stream(reinterpret_cast<const std::uint8_t*>(bytes.data()), static_cast<int>(bytes.size()));
  stream.SetTotalBytesLimit(static_cast<int>(std::min<std::uint64_t>(limits.max_bytes, INT32_MAX)));
  flatcut::v1::JobRequest request;
  if (!request.ParseFromCodedStream(&stream) || !stream.ConsumedEntireMessage()) {
    throw Error(ErrorCode::malformed_protobuf, "the body is not a valid flatcut.v1.JobRequest");
  }
  DecodedJobRequest decoded;
  if (request.has_file()) {
    decoded.file_format = request.file().format();
    decoded.file_data = request.file().data();
  } else if (request.has_arrays()) {
    const auto& arrays = request.arrays();
    if (arrays.positions_size() % 3 != 0) {
      throw Error(ErrorCode::invalid_mesh, "arrays.positions has " + std::to_string(arrays.positions_size()) + " numbers, not 3 per vertex");
    }
    const auto vertex_count = static_cast<std::uint64_t>(arrays.positions_size() / 3);
    check_vertex_limit(vertex_count, limits, "arrays.positions");
    for (int i = 0; i < arrays.positions_size(); ++i) {
      if (!std::isfinite(arrays.positions(i))) {
        throw Error(ErrorCode::non_finite_coordinate, "vertex " + std::to_string(i / 3) + " has a coordinate that is not finite",
                       Location{.vertex = static_cast<std::uint64_t>(i / 3)});
      }
    }
    for (std::uint64_t v = 0; v < vertex_count; ++v) {
      const int at = static_cast<int>(3 * v);
      decoded.soup.positions.push_back({arrays.positions(at), arrays.positions(at + 1), arrays.positions(at + 2)});
    }
    std::vector<std::uint32_t> sizes(arrays.face_sizes().begin(), arrays.face_sizes().end());
    if (sizes.empty()) {
      if (arrays.indices_size() % 3 != 0) {
        throw Error(ErrorCode::invalid_mesh, "arrays.indices has " + std::to_string(arrays.indices_size()) +
                                                " numbers, not 3 per triangle (give face_sizes for other polygons)");
      }
      sizes.assign(static_cast<std::size_t>(arrays.indices_size() / 3), 3);
    }
    check_face_limit(sizes.size(), limits, "arrays.face_sizes");
    std::uint64_t total = 0;
    for (std::size_t f = 0; f < sizes.size(); ++f) {
      if (sizes[f] < 3) {
        throw Error(ErrorCode::invalid_mesh, "face " + std::to_string(f) + " has " + std::to_string(sizes[f]) + " corners, under 3",
                       Location{.face = f});
      }
      check_face_size_limit(sizes[f], limits, "face " + std::to_string(f));
      total += sizes[f];
    }
    if (total != static_cast<std::uint64_t>(arrays.indices_size())) {
      throw Error(ErrorCode::invalid_mesh, "face_sizes add up to " + std::to_string(total) + " corners but indices has " +
                                              std::to_string(arrays.indices_size()));
    }
    int at = 0;
    for (std::uint32_t size : sizes) {
      for (std::uint32_t k = 0; k < size; ++k) {
        const std::uint64_t index = arrays.indices(at++);
        // Out-of-range indices are the intake's to report, with the face; only the sign bit is ours.
        if (index > static_cast<std::uint64_t>(INT64_MAX)) throw Error(ErrorCode::index_out_of_range, "an index exceeds 2^63");
        decoded.soup.add_polygon_corner(static_cast<std::int64_t>(index));
      }
      decoded.soup.close_polygon();
    }
  } else {
    throw Error(ErrorCode::invalid_mesh, "the JobRequest has neither arrays nor file");
  }
  if (request.has_params()) {
    std::string json;
    google::protobuf::util::JsonPrintOptions options;
    options.preserve_proto_field_names = true;
    if (!google::protobuf::util::MessageToJsonString(request.params(), &json, options).ok()) {
      throw Error(ErrorCode::malformed_protobuf, "the params message could not be read");
    }
    decoded.params = nlohmann::json::parse(json);
  }
  return decoded;
}

}  // namespace flatcut::proto
