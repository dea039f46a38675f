#include "common/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace burrow {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDatasetFile = "wang2024.json";

bool HoldsDataset(const fs::path& data) {
  std::error_code ec;
  return fs::is_regular_file(data / kDatasetFile, ec);
}

std::string Normal(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return (ec ? p.lexically_normal() : c).string();
}

}  // namespace

DataLocation FindData() {
  if (const char* env = std::getenv("BURROW_DATA_DIR"); env && *env)
    return {fs::path(env).parent_path().string(), env, DataOrigin::Environment};
  // an installed tool: PREFIX/bin/burrow next to PREFIX/share/burrow
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path share = exe.parent_path() / ".." / "share" / "burrow";
    if (HoldsDataset(share / "data")) {
      std::string root = Normal(share);
      return {root, root + "/data", DataOrigin::Installed};
    }
  }
#ifdef BURROW_SOURCE_DIR
  // a build-tree binary: the checkout it was built from
  if (HoldsDataset(fs::path(BURROW_SOURCE_DIR) / "data"))
    return {BURROW_SOURCE_DIR, std::string(BURROW_SOURCE_DIR) + "/data", DataOrigin::Checkout};
#endif
  return {".", "data", DataOrigin::WorkingDir};
}

std::string DataOriginText(const DataLocation& where) {
  switch (where.origin) {
    case DataOrigin::Environment: return "BURROW_DATA_DIR=" + where.data;
    case DataOrigin::Installed: return "installed data in " + where.root;
    case DataOrigin::Checkout: return "the checkout " + where.root;
    case DataOrigin::WorkingDir: return "./data (working directory)";
  }
  return "";
}

std::string ShippedSceneFile() { return FindData().root + "/scenes/paper.toml"; }

std::string ShippedParamsFile() {
  std::string p = FindData().data + "/calibrated/wang2024.toml";
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? p : "";
}

std::string ShippedCalibrationFile() {
  std::string p = FindData().root + "/calibration/paper.toml";
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? p : "";
}

}  // namespace burrow
