// Fuzzes the scene reader (src/common/scene.h): LoadSceneFromString with --set overrides.
// Input: TOML text. Lines that start with "#set " are also passed as --set overrides (they are
// comments to the TOML parser), so the override parser and the one-of groups get fuzzed too.
// Properties: the reader returns or throws InputError; a scene it accepts passes ValidateScene,
// and its resolved TOML (SceneToToml, what a run's output folder keeps) reads back to the same
// resolved values.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/scene.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("#set ", 0) == 0) overrides.push_back(line.substr(5));

  burrow::LoadedScene loaded;
  try {
    loaded = burrow::LoadSceneFromString(text, "fuzz.toml", overrides);
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(*e.what() != '\0', "an InputError needs a message");
    return 0;
  }
  try {
    burrow::ValidateScene(loaded.scene);
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(false, std::string("the reader accepted a scene that ValidateScene rejects: ") + e.what());
  }
  std::string resolved = burrow::SceneToToml(loaded);
  burrow::LoadedScene again;
  try {
    again = burrow::LoadSceneFromString(resolved, "resolved.toml");
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(false, std::string("the resolved scene does not read back: ") + e.what() + "\n" + resolved);
  }
  FUZZ_CHECK(again.values.size() == loaded.values.size(), "resolved scene has another number of values");
  for (std::size_t i = 0; i < loaded.values.size(); ++i)
    FUZZ_CHECK(again.values[i].key == loaded.values[i].key && again.values[i].text == loaded.values[i].text,
               loaded.values[i].key + " = " + loaded.values[i].text + " reads back as " + again.values[i].text);
  return 0;
}
