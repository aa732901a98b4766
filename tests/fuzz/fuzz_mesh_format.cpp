// libFuzzer entry point for format detection: the format is sniffed from the bytes, as for an upload
// without a named format, and the chosen reader and the intake run. Any input must end in a mesh or a
// flatcut::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/mesh_reader.h"
#include "core/mesh/intake.h"
#include "tests/fuzz/fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const flatcut::ReadLimits limits = flatcut::fuzzing::fuzz_limits();
  try {
    const flatcut::PolygonSoup soup = flatcut::read_mesh(bytes, flatcut::sniff_format(bytes), limits);
    flatcut::IntakeOptions options;
    options.limits = limits;
    flatcut::build_mesh(soup, options);
  } catch (const flatcut::Error&) {
    // Refusing bad input is the expected outcome.
  }
  return 0;
}
