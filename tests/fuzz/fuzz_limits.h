// The read limits every mesh-reading fuzz target uses: small enough that an input cannot make the
// fuzzer allocate past its RSS limit, large enough for the seeds.
#pragma once

#include "core/io/read_limits.h"

namespace flatcut::fuzzing {

inline ReadLimits fuzz_limits() {
  ReadLimits limits;
  limits.max_bytes = 1 << 20;
  limits.max_vertices = 100'000;
  limits.max_faces = 100'000;
  limits.max_face_vertices = 64;
  return limits;
}

}  // namespace flatcut::fuzzing
