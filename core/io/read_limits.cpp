#include "core/io/read_limits.h"

#include <string>

#include "core/errors.h"

namespace flatcut {
namespace {

[[noreturn]] void refuse(ErrorCode code, std::string_view what, std::uint64_t count,
                         const char* noun, std::uint64_t limit) {
  throw LimitError(code, std::string(what) + " has " + std::to_string(count) + " " + noun +
                             ", over the limit of " + std::to_string(limit));
}

}  // namespace

void check_byte_limit(std::uint64_t bytes, const ReadLimits& limits) {
  if (bytes > limits.max_bytes) refuse(ErrorCode::file_too_large, "the file", bytes, "bytes", limits.max_bytes);
}

void check_vertex_limit(std::uint64_t count, const ReadLimits& limits, std::string_view what) {
  if (count > limits.max_vertices) {
    refuse(ErrorCode::mesh_too_large, what, count, "vertices", limits.max_vertices);
  }
}

void check_face_limit(std::uint64_t count, const ReadLimits& limits, std::string_view what) {
  if (count > limits.max_faces) refuse(ErrorCode::mesh_too_large, what, count, "faces", limits.max_faces);
}

void check_face_size_limit(std::uint64_t corners, const ReadLimits& limits, std::string_view what) {
  if (corners > limits.max_face_vertices) {
    refuse(ErrorCode::mesh_too_large, what, corners, "corners in one face", limits.max_face_vertices);
  }
}

}  // namespace flatcut
