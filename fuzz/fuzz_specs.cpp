// Fuzzes the calibration and sweep file readers (calibration/calibrate.h LoadCalibrationSpec,
// src/rom/sweep.h LoadSweepSpec) and the free-parameter validation (ParameterSpace). The readers
// take a path, so each input is written to a per-process file first. They do not open the scene,
// parameter or dataset files the spec names. Property: returns or throws InputError.
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "calibration/calibrate.h"
#include "calibration/parameter_space.h"
#include "common/error.h"
#include "fuzz_util.h"
#include "rom/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/burrow_fuzz_spec_" + std::to_string(getpid()) + ".toml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    burrow::rom::LoadSweepSpec(path);
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(*e.what() != '\0', "an InputError needs a message");
  }
  try {
    burrow::calibration::CalibrationSpec spec = burrow::calibration::LoadCalibrationSpec(path);
    burrow::calibration::ParameterSpace space(spec.parameters);
  } catch (const burrow::InputError& e) {
    FUZZ_CHECK(*e.what() != '\0', "an InputError needs a message");
  }
  return 0;
}
