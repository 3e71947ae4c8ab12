// The progress bar and the signal handlers of `volren render` (see terminal.hpp).
#include "terminal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>

namespace volren_cli {

namespace {

volatile std::sig_atomic_t g_signal = 0;

// SIGHUP: the terminal closed (or the ssh session dropped) under a long render; it stops like
// SIGTERM, keeping the frames rendered, instead of killing the process mid-write.
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void on_signal(int signal) {
  g_signal = signal;
  std::signal(signal, SIG_DFL);  // a second Ctrl-C ends the process at once
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

}  // namespace

void ProgressBar::show(const volren::SequenceProgress& p) {
  if (!enabled_ || p.total < 1) return;
  if (phase_ != p.phase) {
    phase_ = p.phase;
    phase_start_ = p.seconds;
  }
  const double elapsed = p.seconds - phase_start_;
  const double fps = elapsed > 0.0 ? p.done / elapsed : 0.0;
  const double eta = fps > 0.0 ? (p.total - p.done) / fps : 0.0;
  constexpr int kBar = 30;
  const int filled = static_cast<int>(static_cast<long long>(kBar) * p.done / p.total);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kBar - filled), '.');
  char line[200];
  std::snprintf(line, sizeof line, "\rvolren: %-9s [%s] %d/%d frames  %.2f fps  ETA %s  ", p.phase,
                bar.c_str(), p.done, p.total, fps, clock_text(eta).c_str());
  std::cerr << line << std::flush;
  drawn_ = true;
}

void ProgressBar::show_render(const volren::RenderProgress& p) {
  if (!enabled_ || p.total < 1) return;
  const double now =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (render_start_ < 0.0 || p.done == 0) {
    if (render_start_ < 0.0) render_start_ = now;  // stereo's second eye keeps the first's clock
    if (p.done == 0) return;
  }
  const double elapsed = now - render_start_;
  const bool complete = p.done >= p.total;
  if (elapsed < kStillDelay || (!complete && drawn_ && now - render_drawn_ < 0.1)) return;
  render_drawn_ = now;
  const double fraction = static_cast<double>(p.done) / static_cast<double>(p.total);
  const double per_second = elapsed > 0.0 ? fraction / elapsed : 0.0;
  const double eta = per_second > 0.0 ? (1.0 - fraction) / per_second : 0.0;
  constexpr int kBar = 30;
  const int filled = static_cast<int>(kBar * fraction);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kBar - filled), '.');
  char line[200];
  std::snprintf(line, sizeof line, "\rvolren: rendering [%s] %3d%%  ETA %s  ", bar.c_str(),
                static_cast<int>(100.0 * fraction), clock_text(eta).c_str());
  std::cerr << line << std::flush;
  drawn_ = true;
}

void ProgressBar::finish() {
  if (drawn_) std::cerr << "\n";
  drawn_ = false;
}

SignalHandlers::SignalHandlers() {
  g_signal = 0;
  for (int s : kStopSignals) std::signal(s, on_signal);
}

SignalHandlers::~SignalHandlers() {
  for (int s : kStopSignals) std::signal(s, SIG_DFL);
}

int SignalHandlers::received() { return static_cast<int>(g_signal); }

}  // namespace volren_cli
