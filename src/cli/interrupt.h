// SIGINT / SIGTERM for one command: a command that can be stopped (burrow dem, sweep, calibrate)
// holds one InterruptScope for its whole run. The scope installs the handlers, which only set one
// flag; the command passes stop() down to the library (bed preparation, the DEM stages, the sweep,
// the calibration), which polls it between chunks of work and returns what it has with status
// "interrupted". The command then writes its outputs and throws Interrupted, which main() turns
// into exit status kExitInterrupted. A second signal while the first is being handled ends the
// process at once (the default action). The previous handlers are restored when the scope ends;
// a signal that was ignored when the command started (a background job of a script) stays ignored.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace burrow::cli {

/// Exit status of a run stopped by SIGINT / SIGTERM after writing its outputs (128 + SIGINT, as a
/// shell reports a process ended by Ctrl-C).
inline constexpr int kExitInterrupted = 130;

/// Thrown by a command once the outputs of an interrupted run are written; main() prints
/// "burrow: interrupted: <what>" and exits with kExitInterrupted.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InterruptScope {
 public:
  /// Installs the handlers and clears the flag. One scope at a time (asserted).
  InterruptScope();
  ~InterruptScope();  ///< restores the handlers that were there before
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  /// Whether SIGINT or SIGTERM arrived since the scope began.
  bool requested() const;
  /// The signal that arrived first (0: none).
  int signal_number() const;
  /// requested() as a callback for the library's stop options (thread-safe, cheap to poll).
  std::function<bool()> stop() const;
};

}  // namespace burrow::cli
