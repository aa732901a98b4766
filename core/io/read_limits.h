// Caps every reader enforces before it allocates, so that a small hostile file cannot ask for gigabytes.
#pragma once

#include <cstdint>
#include <string_view>

namespace flatcut {

struct ReadLimits {
  std::uint64_t max_bytes = 256ull << 20;      // largest file accepted, in bytes (256 MiB)
  std::uint64_t max_vertices = 10'000'000;     // vertices declared or read
  std::uint64_t max_faces = 20'000'000;        // polygons declared or read (and triangles after splitting)
  std::uint32_t max_face_vertices = 1024;      // corners of one polygon before it is refused
};

// Each throws LimitError naming the limit when `count` exceeds it; `what` names the input ("OFF header").
void check_byte_limit(std::uint64_t bytes, const ReadLimits& limits);
void check_vertex_limit(std::uint64_t count, const ReadLimits& limits, std::string_view what);
void check_face_limit(std::uint64_t count, const ReadLimits& limits, std::string_view what);
void check_face_size_limit(std::uint64_t corners, const ReadLimits& limits, std::string_view what);

}  // namespace flatcut
