// Helpers of the LIGGGHTS tests: a fresh temporary folder, whether LIGGGHTS can run here, and a
// deck run with mpirun -np 2 in its folder.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace burrow_test {

inline std::filesystem::path LiggghtsTempDir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("burrow_liggghts_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  return d;
}

/// liggghts and mpirun are on the PATH (Debian packages liggghts, openmpi-bin)
inline bool LiggghtsAvailable() {
  return std::system("command -v liggghts >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1") == 0;
}

/// Runs DIR/in.burrow with 2 ranks (exit status; output in DIR/mpirun.out and DIR/log.liggghts).
/// OpenMPI wants --allow-run-as-root as root; --oversubscribe and --bind-to none keep it running on
/// a machine shared with other jobs; timeout bounds a hung run.
inline int RunLiggghts(const std::filesystem::path& deck, const std::string& extra = "") {
  std::string cmd = "cd " + deck.string() + " && timeout 900 mpirun -np 2 --oversubscribe --bind-to none " +
                    std::string(geteuid() == 0 ? "--allow-run-as-root " : "") +
                    "liggghts -in in.burrow -echo none -screen /dev/null -log log.liggghts " + extra +
                    " > mpirun.out 2>&1";
  int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

}  // namespace burrow_test
