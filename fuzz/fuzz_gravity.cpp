// Fuzzes the command-line gravity parser (src/common/gravity.h ParseGravity): "moon", "5", "1/6",
// "5g", "3.71 m/s2". Properties: returns or throws InputError; an accepted gravity is finite, in
// the allowed range, and g = N * 9.81 m/s2.
#include <cmath>
#include <cstdint>
#include <string>

#include "common/error.h"
#include "common/gravity.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  burrow::Gravity g;
  try {
    g = burrow::ParseGravity(text, "--gravity");
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(*e.what() != '\0', "an InputError needs a message");
    return 0;
  }
  FUZZ_CHECK(std::isfinite(g.g) && std::isfinite(g.N), "non-finite gravity from \"" + text + "\"");
  FUZZ_CHECK(g.N >= burrow::kMinN && g.N <= burrow::kMaxN, "gravity out of range from \"" + text + "\"");
  FUZZ_CHECK(std::fabs(g.g - g.N * burrow::kEarthGravity) <= 1e-12 * g.g, "g != N * 9.81 for \"" + text + "\"");
  return 0;
}
