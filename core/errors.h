// The error catalog and the core's exception family. Every error flatcut reports, whether the core
// throws it (a file that does not parse, a mesh over a limit) or the service answers it (an unknown job,
// a full queue), has one ErrorCode here, and core/errors.cpp gives each its one stable name (the
// problem+json `code`), HTTP status and title. The service, the CLI and the clients read them from there;
// a test checks the catalog against the OpenAPI document.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace flatcut {

enum class ErrorCode : std::uint8_t {
  // The mesh file or arrays (the core's readers and intake).
  parse_error,            // not a well-formed file of its format
  truncated_file,         // the file ends before what it declares
  unsupported_format,     // a format or variant flatcut does not read
  io_error,               // the file cannot be read from disk
  file_too_large,         // more bytes than the limit
  mesh_too_large,         // more vertices, faces or corners per face than the limit
  invalid_mesh,           // read, but defects that cannot be repaired (or any defect in strict mode)
  empty_mesh,             // no usable face
  non_finite_coordinate,  // a coordinate that is NaN or infinite
  index_out_of_range,     // a face corner that names no vertex
  // A job run.
  job_stopped,        // stopped at a checkpoint, as its control asked
  deadline_exceeded,  // ran past the job's time limit
  internal_error,     // a fault of flatcut's own
  // The request's form (the service).
  malformed_json,
  max_depth,      // JSON nested too deep
  duplicate_key,  // a JSON object with the same key twice
  malformed_protobuf,
  invalid_base64,
  invalid_envelope,  // the body is not {"mesh": ..., "params": ...}
  unknown_field,
  unexpected_query,  // query parameters beside a JSON or protobuf body
  unknown_parameter,
  invalid_parameter_type,
  invalid_parameter,  // a parameter's value outside its range or choices
  invalid_format,     // ?format= names no result format
  invalid_idempotency_key,
  idempotency_key_reused,  // the same key with a different request
  format_required,         // application/octet-stream without ?format=
  unsupported_media_type,
  unsupported_encoding,
  not_acceptable,
  // HTTP framing (the listener).
  length_required,
  body_too_large,
  headers_too_large,
  truncated_body,  // the connection ended inside the body
  invalid_target,  // the path or query is not valid percent-encoding
  target_too_long,
  malformed_request,     // not HTTP/1.1: a bad request line, header or chunk, conflicting lengths
  request_timeout,       // the headers or the body did not arrive in time
  too_many_connections,  // every connection slot holds a request in progress
  // Resources and the service's state.
  unauthorized,
  not_found,  // no resource at the path
  method_not_allowed,
  job_not_found,
  job_expired,
  job_not_finished,
  job_finished,   // cancelling a job that has already ended
  job_failed,     // asking for the result of a failed job
  job_cancelled,  // asking for the result of a cancelled job
  queue_full,
  busy,  // every synchronous slot taken
  shutting_down,
  store_unwritable,  // the job store cannot write (disk full, an I/O error): retry later
};

struct ErrorKind {
  ErrorCode code;
  std::string_view name;   // the stable `code` of problem+json and of job errors, e.g. "parse-error"
  int http_status;         // what the service answers with it
  std::string_view title;  // a short summary for people, the same for every occurrence
};

// Every code, in the enum's order.
std::span<const ErrorKind> error_catalog();
const ErrorKind& kind_of(ErrorCode code);
inline std::string_view to_string(ErrorCode code) { return kind_of(code).name; }
// The code of a name from the catalog (a stored job's error, say).
std::optional<ErrorCode> parse_error_code(std::string_view name);

// Where in the user's input a problem sits. Every field is optional: a binary file has byte offsets but
// no lines, in-memory arrays have neither.
struct Location {
  std::optional<std::uint64_t> line{};         // 1-based line of a text file
  std::optional<std::uint64_t> byte_offset{};  // 0-based offset into the file
  std::optional<std::uint64_t> face{};         // the user's 0-based face number
  std::optional<std::uint64_t> vertex{};       // the user's 0-based vertex number
  std::string parameter{};                     // invalid_parameter: the job parameter whose value is wrong
};

// The message is for people and names what is wrong and where.
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message, Location where = {})
      : std::runtime_error(message), code_(code), where_(where) {}
  ErrorCode code() const noexcept { return code_; }
  const Location& where() const noexcept { return where_; }

 private:
  ErrorCode code_;
  Location where_;
};

// The bytes are not a well-formed file of the claimed format: parse_error, truncated_file,
// unsupported_format, io_error.
class ParseError : public Error {
 public:
  using Error::Error;
};

// The input is larger than a configured cap (bytes, vertices, faces, vertices per face): mesh_too_large
// or file_too_large; the message states the limit.
class LimitError : public Error {
 public:
  using Error::Error;
};

// The mesh parsed but cannot be used: unrepairable defects, or any defect in strict mode. The defect list
// itself travels in InvalidMeshError (mesh/intake.h), which derives from this.
class MeshError : public Error {
 public:
  using Error::Error;
};

}  // namespace flatcut
