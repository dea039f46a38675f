// SIGINT / SIGTERM for one long library call (a DEM run, a sweep, a calibration, a sizing): the
// caller holds one InterruptScope for the whole call. The scope installs the handlers, which only
// set one flag; the caller passes stop() down to the library (bed preparation, the DEM stages, the
// sweep, the calibration), which polls it between chunks of work and returns what it has with
// status "interrupted". The caller then reports the partial result: the command-line tool writes
// its outputs and exits with status 130 (cli/interrupt.h), the Python module raises
// burrow.Interrupted (python/). A second signal more than a second after the first ends the
// process at once (the default action); a repeat within that second is the same request (`timeout
// -s INT` sends the signal to the process and again to its process group). The previous handlers
// are restored when the scope ends; a signal that was ignored when the scope began (a background
// job of a script) stays ignored.
#pragma once

#include <functional>

namespace burrow {

class InterruptScope {
 public:
  /// Installs the handlers and clears the flag. One scope at a time (asserted; Active() tells).
  InterruptScope();
  ~InterruptScope();  ///< restores the handlers that were there before
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  /// Whether a scope is alive (a caller that may nest, like the Python module, asks first).
  static bool Active();

  /// Whether SIGINT or SIGTERM arrived since the scope began.
  bool requested() const;
  /// The signal that arrived first (0: none).
  int signal_number() const;
  /// requested() as a callback for the library's stop options (thread-safe, cheap to poll).
  std::function<bool()> stop() const;
};

}  // namespace burrow
