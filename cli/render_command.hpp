// `volren render`: scene files to images (.png, .npy) and, for animated scenes, movies (.mp4 or
// numbered PNGs), with stereo, output post-processing and a progress bar (docs/animation.md).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>

namespace volren_cli {

/// Adds `render` to the application; after parsing, run() executes it when it was chosen.
class RenderCommand {
 public:
  explicit RenderCommand(CLI::App& app);
  ~RenderCommand();
  RenderCommand(const RenderCommand&) = delete;
  RenderCommand& operator=(const RenderCommand&) = delete;

  bool selected() const;
  /// Runs the command; returns the exit code (errors are thrown as volren::Error).
  int run() const;

 private:
  struct Args;
  std::unique_ptr<Args> args_;
  CLI::App* command_ = nullptr;
};

}  // namespace volren_cli
