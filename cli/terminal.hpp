// What `volren render` shows and hears on the terminal: a one-line progress bar on stderr, and
// SIGINT/SIGTERM/SIGHUP turned into a request to stop between frames.
#pragma once

#include <string>

#include "volren/frames.hpp"

namespace volren_cli {

/// "volren: rendering [#####.....] 120/240 frames  2.40 fps  ETA 0:50" on one terminal line,
/// redrawn for every SequenceProgress; a new phase restarts the rate and the estimate.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void show(const volren::SequenceProgress& p);
  /// Ends the bar's line (once), so that later output starts on a line of its own.
  void finish();

 private:
  bool enabled_;
  bool drawn_ = false;
  std::string phase_;
  double phase_start_ = 0.0;
};

/// While one exists, SIGINT, SIGTERM and SIGHUP only record the signal (received()); a second
/// one ends the process at once. The default handlers come back however the render ends, so an
/// error leaves no handler behind that swallows Ctrl-C.
class SignalHandlers {
 public:
  SignalHandlers();
  ~SignalHandlers();
  SignalHandlers(const SignalHandlers&) = delete;
  SignalHandlers& operator=(const SignalHandlers&) = delete;

  /// The signal received since the handlers were installed, 0 for none.
  static int received();
};

}  // namespace volren_cli
