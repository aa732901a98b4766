#include "core/errors.h"

#include <array>

namespace flatcut {
namespace {

using enum ErrorCode;

// The catalog, in the enum's order: kind_of() indexes it.
constexpr std::array catalog{
    ErrorKind{parse_error, "parse-error", 422, "The mesh file is malformed"},
    ErrorKind{truncated_file, "truncated-file", 422, "The mesh file ends early"},
    ErrorKind{unsupported_format, "unsupported-format", 422, "The mesh format is not supported"},
    ErrorKind{io_error, "io-error", 422, "The mesh file cannot be read"},
    ErrorKind{file_too_large, "file-too-large", 413, "The file is over the size limit"},
    ErrorKind{mesh_too_large, "mesh-too-large", 413, "The mesh is over a size limit"},
    ErrorKind{invalid_mesh, "invalid-mesh", 422, "The mesh cannot be used"},
    ErrorKind{empty_mesh, "empty-mesh", 422, "The mesh has no usable face"},
    ErrorKind{non_finite_coordinate, "non-finite-coordinate", 422, "A coordinate is not finite"},
    ErrorKind{index_out_of_range, "index-out-of-range", 422, "A face names a vertex that does not exist"},
    ErrorKind{job_stopped, "job-stopped", 503, "The job was stopped"},
    ErrorKind{deadline_exceeded, "deadline-exceeded", 504, "The job ran past its time limit"},
    ErrorKind{internal_error, "internal-error", 500, "Internal error"},
    ErrorKind{malformed_json, "malformed-json", 400, "The body is not valid JSON"},
    ErrorKind{max_depth, "max-depth", 400, "The JSON nests too deep"},
    ErrorKind{duplicate_key, "duplicate-key", 400, "A JSON object repeats a key"},
    ErrorKind{malformed_protobuf, "malformed-protobuf", 400, "The body is not a valid protobuf message"},
    ErrorKind{invalid_base64, "invalid-base64", 400, "The data is not valid base64"},
    ErrorKind{invalid_envelope, "invalid-envelope", 400, "The request body has the wrong shape"},
    ErrorKind{unknown_field, "unknown-field", 400, "The request has an unknown field"},
    ErrorKind{unexpected_query, "unexpected-query", 400, "Parameters belong in the body"},
    ErrorKind{unknown_parameter, "unknown-parameter", 400, "Unknown parameter"},
    ErrorKind{invalid_parameter_type, "invalid-parameter-type", 400, "A parameter has the wrong type"},
    ErrorKind{invalid_parameter, "invalid-parameter", 422, "A parameter is out of range"},
    ErrorKind{invalid_format, "invalid-format", 400, "Unknown result format"},
    ErrorKind{invalid_idempotency_key, "invalid-idempotency-key", 400, "The Idempotency-Key is malformed"},
    ErrorKind{idempotency_key_reused, "idempotency-key-reused", 422,
              "The Idempotency-Key was used for another request"},
    ErrorKind{format_required, "format-required", 415, "The mesh format must be named"},
    ErrorKind{unsupported_media_type, "unsupported-media-type", 415, "Unsupported media type"},
    ErrorKind{unsupported_encoding, "unsupported-encoding", 415, "Unsupported content encoding"},
    ErrorKind{not_acceptable, "not-acceptable", 406, "No acceptable result format"},
    ErrorKind{length_required, "length-required", 411, "The body needs a Content-Length"},
    ErrorKind{body_too_large, "body-too-large", 413, "The body is over the size limit"},
    ErrorKind{headers_too_large, "headers-too-large", 431, "The request headers are too large"},
    ErrorKind{truncated_body, "truncated-body", 400, "The body ended early"},
    ErrorKind{invalid_target, "invalid-target", 400, "The request target is malformed"},
    ErrorKind{target_too_long, "target-too-long", 414, "The request target is too long"},
    ErrorKind{malformed_request, "malformed-request", 400, "The request is not valid HTTP/1.1"},
    ErrorKind{request_timeout, "request-timeout", 408, "The request did not arrive in time"},
    ErrorKind{too_many_connections, "too-many-connections", 503, "Every connection slot is busy"},
    ErrorKind{unauthorized, "unauthorized", 401, "An API key is needed"},
    ErrorKind{not_found, "not-found", 404, "No such resource"},
    ErrorKind{method_not_allowed, "method-not-allowed", 405, "Method not allowed"},
    ErrorKind{job_not_found, "job-not-found", 404, "No such job"},
    ErrorKind{job_expired, "job-expired", 410, "The job has expired"},
    ErrorKind{job_not_finished, "job-not-finished", 409, "The job has not finished"},
    ErrorKind{job_finished, "job-finished", 409, "The job has already finished"},
    ErrorKind{job_failed, "job-failed", 409, "The job failed"},
    ErrorKind{job_cancelled, "job-cancelled", 409, "The job was cancelled"},
    ErrorKind{queue_full, "queue-full", 429, "The job queue is full"},
    ErrorKind{busy, "busy", 429, "Every synchronous slot is busy"},
    ErrorKind{shutting_down, "shutting-down", 503, "The service is shutting down"},
    ErrorKind{store_unwritable, "store-unwritable", 503, "The service cannot store jobs now"},
};

constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < catalog.size(); ++i) {
    if (catalog[i].code != static_cast<ErrorCode>(i)) return false;
  }
  return true;
}
static_assert(in_enum_order(), "the catalog lists every ErrorCode once, in the enum's order");

}  // namespace

std::span<const ErrorKind> error_catalog() { return catalog; }

const ErrorKind& kind_of(ErrorCode code) { return catalog[static_cast<std::size_t>(code)]; }

std::optional<ErrorCode> parse_error_code(std::string_view name) {
  for (const ErrorKind& kind : catalog) {
    if (kind.name == name) return kind.code;
  }
  return std::nullopt;
}

}  // namespace flatcut
