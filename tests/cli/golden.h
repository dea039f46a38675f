// Golden summaries: a run's summary JSON compared with a committed file in tests/golden/, key by
// key: text and integers exactly, numbers within 1e-9 relative (a change of a formula's evaluation
// order moves the last bits; a change of behaviour moves far more). Wall times and file locations
// are left out. BURROW_UPDATE_GOLDEN=1 rewrites the files instead of comparing (only when an output
// is meant to change; the commit says why).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace burrow_test {

inline const std::set<std::string> kIgnored = {"wall_time_s", "wall_time_probe_s", "wall_time_total_s", "source", "command",
                                               "solver_time_s", "time_per_cycle_s",
                                        "bed_file", "cache_file", "data_dir", "dataset"};

inline std::filesystem::path GoldenPath(const std::string& name) { return std::filesystem::path(BURROW_SOURCE_DIR) / "tests" / "golden" / name; }

// every difference between `got` and `want` below `path`, one line each
inline void Compare(const nlohmann::json& got, const nlohmann::json& want, const std::string& path,
             std::vector<std::string>* diffs) {
  if (diffs->size() > 20) return;
  if (want.is_object()) {
    if (!got.is_object()) {
      diffs->push_back(path + ": not an object");
      return;
    }
    for (auto it = want.begin(); it != want.end(); ++it) {
      if (kIgnored.count(it.key())) continue;
      if (!got.contains(it.key())) {
        diffs->push_back(path + "." + it.key() + ": missing");
        continue;
      }
      Compare(got[it.key()], it.value(), path + "." + it.key(), diffs);
    }
    for (auto it = got.begin(); it != got.end(); ++it)
      if (!want.contains(it.key()) && !kIgnored.count(it.key())) diffs->push_back(path + "." + it.key() + ": new key");
    return;
  }
  if (want.is_array()) {
    if (!got.is_array() || got.size() != want.size()) {
      diffs->push_back(path + ": array of " + std::to_string(want.size()) + " expected, got " + got.dump().substr(0, 200));
      return;
    }
    for (size_t i = 0; i < want.size(); ++i) Compare(got[i], want[i], path + "[" + std::to_string(i) + "]", diffs);
    return;
  }
  if (want.is_number_float() || (want.is_number() && got.is_number_float())) {
    if (!got.is_number()) {
      diffs->push_back(path + ": " + got.dump() + " is not a number (" + want.dump() + " expected)");
      return;
    }
    const double a = got.get<double>(), b = want.get<double>();
    if (std::abs(a - b) > 1e-9 * std::max(std::abs(a), std::abs(b)) + 1e-300)
      diffs->push_back(path + ": " + got.dump() + " != " + want.dump());
    return;
  }
  if (got != want) diffs->push_back(path + ": " + got.dump() + " != " + want.dump());
}

inline void ExpectGolden(const nlohmann::json& got, const std::string& name) {
  const std::filesystem::path file = GoldenPath(name);
  if (const char* u = std::getenv("BURROW_UPDATE_GOLDEN"); u && std::string(u) == "1") {
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << got.dump(1) << "\n";
    return;
  }
  std::ifstream in(file);
  ASSERT_TRUE(in) << "no golden file " << file << " (BURROW_UPDATE_GOLDEN=1 writes it)";
  const nlohmann::json want = nlohmann::json::parse(in);
  std::vector<std::string> diffs;
  Compare(got, want, name, &diffs);
  std::string all;
  for (const auto& d : diffs) all += d + "\n";
  EXPECT_TRUE(diffs.empty()) << all;
}

}  // namespace burrow_test
