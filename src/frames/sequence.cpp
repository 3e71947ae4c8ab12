// Frames of a scene and sequences of them (see volren/frames.hpp).
//
// Sequence normalization needs the min and max over all frames before the first frame can be
// finished. Frames are kept in memory (as float RGB when the sink has no use for alpha, as a movie
// has not) when that fits in the memory budget (by default half of the host memory volren has left:
// 240 frames of 800 x 500 are 1.15 GB); otherwise every frame is rendered twice, once for the range
// and once to finish it, which costs time but no memory. Kept frames are finished a batch at a time
// on all cores (normalize, gamma, complement: several milliseconds each), then handed to the sink
// in order.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <future>
#include <memory>
#include <span>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "volren/animation.hpp"
#include "volren/error.hpp"
#include "volren/frames.hpp"
#include "volren/limits.hpp"
#include "volren/stereo.hpp"

namespace volren {

namespace {

[[noreturn]] void fail(const std::string& argument, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, argument, rule);
}

class Clock {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// The options' progress and cancellation callbacks.
class Steps {
 public:
  Steps(const SequenceOptions& options, const Clock& clock) : options_(options), clock_(clock) {}

  void report(const char* phase, int done, int total) const {
    if (options_.progress) options_.progress({done, total, phase, clock_.seconds()});
  }
  bool cancelled() const { return options_.cancelled && options_.cancelled(); }

 private:
  const SequenceOptions& options_;
  const Clock& clock_;
};

/// Copies the first `channels` (3 or 4) values of every pixel.
void keep_pixels(const Image& image, int channels, float* dst) {
  const std::size_t pixels = image.rgba.size() / 4;
  const std::size_t c = static_cast<std::size_t>(channels);
  for (std::size_t p = 0; p < pixels; ++p) std::copy_n(image.rgba.data() + 4 * p, c, dst + c * p);
}

Image kept_image(const float* src, int channels, int w, int h) {
  Image img(w, h);
  const std::size_t pixels = img.rgba.size() / 4;
  const std::size_t c = static_cast<std::size_t>(channels);
  for (std::size_t p = 0; p < pixels; ++p) std::copy_n(src + c * p, c, img.rgba.data() + 4 * p);
  return img;
}

/// Finishes the kept frames [0, count) of `kept` (`channels` floats a pixel) on several threads,
/// a batch at a time, and hands them to the sink in order; with `may_stop`, stops between
/// batches when cancelled. Returns the frames delivered.
int finish_kept(const float* kept, int channels, int count, int first, int w, int h,
                const OutputOptions& output, const ColorRange& range, unsigned threads,
                bool may_stop, FrameSink& sink, const Steps& steps) {
  const std::size_t frame_floats = static_cast<std::size_t>(w) * h * channels;
  // A batch holds at most 256 MB of finished frames.
  const std::size_t frame_bytes = static_cast<std::size_t>(w) * h * 4 * sizeof(float);
  const std::size_t by_memory = std::max<std::size_t>(1, (std::size_t{256} << 20) / frame_bytes);
  const std::size_t cores =
      threads > 0 ? threads : std::clamp(std::thread::hardware_concurrency(), 1u, 16u);
  const int batch = static_cast<int>(std::min(by_memory, cores));
  std::vector<Image> finished(static_cast<std::size_t>(batch));
  int delivered = 0;
  for (int b = 0; b < count; b += batch) {
    if (may_stop && b > 0 && steps.cancelled()) break;
    const int n = std::min(batch, count - b);
    std::vector<std::future<void>> work;
    for (int k = 0; k < n; ++k) {
      const float* src = kept + frame_floats * static_cast<std::size_t>(b + k);
      const auto finish = [&, k, src] {
        finished[static_cast<std::size_t>(k)] =
            finish_frame(kept_image(src, channels, w, h), output, range);
      };
      try {
        work.push_back(std::async(std::launch::async, finish));
      } catch (const std::system_error&) {
        // No thread could be started (the system's limit): this thread finishes the frame.
        work.push_back(std::async(std::launch::deferred, finish));
      }
    }
    for (std::future<void>& done : work) done.get();  // rethrows a frame's error
    for (int k = 0; k < n; ++k) {
      sink.add(first + b + k, finished[static_cast<std::size_t>(k)]);
      ++delivered;
      steps.report("writing", delivered, count);
    }
  }
  return delivered;
}

}  // namespace

int frame_count(const Scene& scene) { return scene.animation ? scene.animation->frames : 1; }

int frame_width(const Scene& scene) {
  return scene.stereo && scene.stereo->mode == StereoMode::side_by_side ? 2 * scene.width
                                                                        : scene.width;
}

void require_image_size(const Scene& scene) {
  if (scene.width == 0 && scene.height == 0) {
    fail("image",
         "the scene gives no image size: add \"image\": {\"width\": W, \"height\": H} "
         "(docs/parameters.md)");
  }
}

void render_frame_into(Renderer& renderer, const Scene& scene, int frame, Image& out) {
  require_image_size(scene);
  if (frame < 0 || frame >= frame_count(scene)) {
    fail("frame", "must be in [0, " + std::to_string(frame_count(scene)) + ") (frames are " +
                      "0-based), got " + std::to_string(frame));
  }
  std::vector<Pass> animated;
  std::span<const Pass> passes = scene.passes;
  Camera camera = scene.camera;
  if (scene.animation) {
    animated = animate_passes(scene.passes, *scene.animation, frame);
    passes = animated;
    camera = animate_camera(scene.camera, *scene.animation, frame);
  }
  try {
    if (scene.stereo) {
      out = render_stereo(renderer, passes, camera, scene.width, scene.height, *scene.stereo,
                          scene.combine);
    } else {
      renderer.render_into(passes, camera, scene.width, scene.height, out, scene.combine);
    }
  } catch (const Error& e) {
    if (!scene.animation) throw;
    throw Error(e.category(), "frame " + std::to_string(frame), e.what());
  }
}

Image render_frame(Renderer& renderer, const Scene& scene, int frame) {
  Image image;
  render_frame_into(renderer, scene, frame, image);
  return image;
}

void ImageSink::add(int frame, const Image& finished) {
  numbers.push_back(frame);
  frames.push_back(finished);
}

const char* to_string(SequenceStrategy strategy) noexcept {
  switch (strategy) {
    case SequenceStrategy::automatic:
      return "automatic";
    case SequenceStrategy::in_memory:
      return "in_memory";
    case SequenceStrategy::render_twice:
      return "render_twice";
  }
  return "automatic";
}

SequenceReport render_sequence(Renderer& renderer, const Scene& scene, FrameSink& sink,
                               const SequenceOptions& options) {
  const int total = frame_count(scene);
  SequenceReport report;
  report.first = options.first;
  report.last = options.last < 0 ? total : options.last;
  if (report.first < 0 || report.first >= total || report.last <= report.first ||
      report.last > total) {
    fail("frames", "must be A:B with 0 <= A < B <= " + std::to_string(total) +
                       " (frames 0-based, B excluded), got " + std::to_string(options.first) + ":" +
                       std::to_string(report.last));
  }
  if (options.finishing_threads > static_cast<unsigned>(max_cpu_threads())) {
    fail("finishing_threads", "must be in [0, " + std::to_string(max_cpu_threads()) +
                                  "] (0 = the hardware threads, at most 16), got " +
                                  std::to_string(options.finishing_threads));
  }
  const int first = report.first;
  const int last = report.last;
  const int count = last - first;
  const int w = frame_width(scene);
  const int h = scene.height;
  const OutputOptions& output = scene.output;
  const Clock clock;

  report.sequence_normalized = output.normalize == Normalization::sequence;
  const int channels = sink.needs_alpha() ? 4 : 3;
  const std::size_t frame_floats = static_cast<std::size_t>(w) * h * channels;
  if (report.sequence_normalized) {
    report.strategy = options.strategy;
    if (report.strategy == SequenceStrategy::automatic) {
      std::size_t budget = options.memory_budget;
      if (budget == 0) {
        const std::size_t limit = max_host_bytes();
        const std::size_t used = host_bytes_in_use();
        budget = limit > used ? (limit - used) / 2 : 0;
      }
      const bool fits = frame_floats * sizeof(float) <= budget / static_cast<std::size_t>(count);
      report.strategy = fits ? SequenceStrategy::in_memory : SequenceStrategy::render_twice;
      if (!fits && options.note) {
        options.note(std::to_string(count) + " frames of " + std::to_string(w) + "x" +
                     std::to_string(h) +
                     " do not fit in memory for sequence normalization; rendering each twice");
      }
    }
  }
  const bool twice = report.strategy == SequenceStrategy::render_twice;
  const Steps steps(options, clock);

  Image img;
  if (!report.sequence_normalized) {
    for (int f = first; f < last && !steps.cancelled(); ++f) {
      render_frame_into(renderer, scene, f, img);
      sink.add(f, finish_frame(img, output));
      ++report.delivered;
      steps.report("rendering", report.delivered, count);
    }
    report.render_seconds = clock.seconds();
  } else if (!twice) {
    check_host_allocation(frame_floats * static_cast<std::size_t>(count), sizeof(float), "frames");
    // Not zero-filled: a frame's pixels are written before they are read, and filling the
    // whole sequence first cost time and memory before the first frame was rendered.
    const std::unique_ptr<float[]> kept =
        std::make_unique_for_overwrite<float[]>(frame_floats * static_cast<std::size_t>(count));
    int rendered = 0;
    for (int f = first; f < last && !steps.cancelled(); ++f) {
      render_frame_into(renderer, scene, f, img);
      report.range.extend(img, "frame");
      keep_pixels(img, channels, kept.get() + frame_floats * static_cast<std::size_t>(rendered));
      ++rendered;
      steps.report("rendering", rendered, count);
    }
    report.render_seconds = clock.seconds();
    report.range_frames = rendered;
    // Cancelled while rendering: every frame rendered so far, normalized over those frames.
    // Cancelled while writing: the frames written by then.
    if (rendered > 0) {
      report.delivered = finish_kept(kept.get(), channels, rendered, first, w, h, output, report.range,
                                     options.finishing_threads, rendered == count, sink, steps);
    }
  } else {
    int measured = 0;
    for (int f = first; f < last && !steps.cancelled(); ++f) {
      render_frame_into(renderer, scene, f, img);
      report.range.extend(img, "frame");
      ++measured;
      steps.report("pass 1/2", measured, count);
    }
    // Cancelled in the first pass: no frame can be finished without rendering it again.
    if (measured == count) {
      report.range_frames = count;
      for (int f = first; f < last && !steps.cancelled(); ++f) {
        render_frame_into(renderer, scene, f, img);
        sink.add(f, finish_frame(img, output, report.range));
        ++report.delivered;
        steps.report("pass 2/2", report.delivered, count);
      }
    }
    report.render_seconds = clock.seconds();
  }
  report.cancelled = report.delivered < count;
  sink.close();
  report.seconds = clock.seconds();
  return report;
}

}  // namespace volren
