// libFuzzer entry point for one reader (chosen at build time) followed by the intake: any input must end
// in a mesh or a flatcut::Error, never a crash, a leak, a hang or an allocation past the caps.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include FLATCUT_FUZZ_HEADER
#include "core/mesh/intake.h"
#include "tests/fuzz/fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const flatcut::ReadLimits limits = flatcut::fuzzing::fuzz_limits();
  try {
    const flatcut::PolygonSoup soup =
        flatcut::FLATCUT_FUZZ_READER(std::string_view(reinterpret_cast<const char*>(data), size), limits);
    flatcut::IntakeOptions options;
    options.limits = limits;
    // Inputs of odd length take the tolerance weld, wide enough that near vertices cluster in chains.
    if (size % 2 == 1) {
      options.weld = flatcut::WeldMode::tolerance;
      options.weld_tolerance = 1e-3;
    }
    flatcut::build_mesh(soup, options);
  } catch (const flatcut::Error&) {
    // Refusing bad input is the expected outcome.
  }
  return 0;
}
