// Fuzzes the dataset reader (src/common/dataset.h ParseDataset), which reads data/wang2024.json
// and the datasets `burrow dataset` writes for calibration. Property: returns or throws InputError.
#include <cstdint>
#include <string>

#include "common/dataset.h"
#include "common/error.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    burrow::Dataset ds = burrow::ParseDataset(text, "fuzz.json");
    for (const auto& q : burrow::Quantities(ds)) burrow::FindAll(ds, q);
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(*e.what() != '\0', "an InputError needs a message");
  }
  return 0;
}
