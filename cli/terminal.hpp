// What `volren render` shows and hears on the terminal: a one-line progress bar on stderr, and
// SIGINT/SIGTERM/SIGHUP turned into a request to stop between frames.
#pragma once

#include <string>

#include "volren/frames.hpp"
#include "volren/renderer.hpp"

namespace volren_cli {

/// "volren: rendering [#####.....] 120/240 frames  2.40 fps  ETA 0:50" on one terminal line,
/// redrawn for every SequenceProgress; a new phase restarts the rate and the estimate.
/// For one image, "volren: rendering [#####.....]  48%  ETA 0:03", drawn only once the render
/// has taken kStillDelay seconds (a quick still shows nothing) and then at most every 0.1 s.
class ProgressBar {
 public:
  static constexpr double kStillDelay = 1.0;

  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void show(const volren::SequenceProgress& p);
  /// One render call's progress (RendererOptions::progress); done = 0 starts its clock.
  void show_render(const volren::RenderProgress& p);
  /// Ends the bar's line (once), so that later output starts on a line of its own.
  void finish();

 private:
  bool enabled_;
  bool drawn_ = false;
  std::string phase_;
  double phase_start_ = 0.0;
  double render_start_ = -1.0;  ///< seconds (steady clock) when the render began; -1: none yet
  double render_drawn_ = 0.0;   ///< when the still's bar was last drawn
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
