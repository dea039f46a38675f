// Fuzzes the summary reader (src/common/cycle.h SummaryFromJson) the way `burrow dataset` and
// `burrow scale` read a summary file: JSON text, a single summary or a burrow paper summary with
// "levels". Properties: reading returns or throws InputError (invalid JSON included); a summary
// it accepts writes back (ToJson) to JSON that reads again to the same JSON.
#include <cstdint>
#include <string>

#include "common/cycle.h"
#include "common/error.h"
#include "common/scaling.h"
#include "fuzz_util.h"

namespace {

void RoundTrip(const burrow::RunSummary& s) {
  nlohmann::json once = burrow::ToJson(s);
  burrow::RunSummary back;
  try {
    back = burrow::SummaryFromJson(once, "written");
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(false, std::string("a summary written by ToJson does not read back: ") + e.what());
  }
  FUZZ_CHECK(burrow::ToJson(back) == once, "summary changes on a write/read round trip: " + once.dump());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const burrow::RunSummary& s : burrow::SummariesFromJsonText(text, "summary fuzz.json")) RoundTrip(s);
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(*e.what() != '\0', "an InputError needs a message");
  }
  // burrow scale SUMMARY --to 5
  try {
    burrow::ScaleSummary(burrow::SummaryJsonFromText(text, "summary fuzz.json"), 5.0);
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(*e.what() != '\0', "an InputError needs a message");
  }
  return 0;
}
