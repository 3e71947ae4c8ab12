// Scenes into files: the movie sink and render_file (see volren/frames.hpp).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <string>
#include <system_error>

#include "io/atomic_file.hpp"
#include "volren/error.hpp"
#include "volren/frames.hpp"
#include "volren/io.hpp"

namespace volren {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// OUT_0120.png beside OUT.mp4.
fs::path side_png_path(const fs::path& movie, int frame) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "%04d", frame);
  return movie.parent_path() / (movie.stem().string() + "_" + digits + ".png");
}

MovieOptions movie_options(const Scene& scene, int first_frame) {
  MovieOptions options;
  options.fps = scene.output.fps.value_or(scene.animation ? scene.animation->fps : 24.0);
  options.first_number = first_frame;
  return options;
}

}  // namespace

MovieSink::MovieSink(const fs::path& path, const Scene& scene, int first_frame)
    : path_(path),
      writer_(std::make_unique<MovieWriter>(path, frame_width(scene), scene.height,
                                            movie_options(scene, first_frame))),
      fps_(movie_options(scene, first_frame).fps),
      mp4_(!MovieWriter::is_sequence_pattern(path)),
      png_frames_(scene.output.png_frames) {}

MovieSink::~MovieSink() = default;

void MovieSink::add(int frame, const Image& finished) {
  writer_->add_frame(finished);
  ++added_;
  if (mp4_ && std::find(png_frames_.begin(), png_frames_.end(), frame) != png_frames_.end()) {
    // Committed with the movie, so an abandoned render leaves the older stills in place.
    side_pngs_.push_back(side_png_path(path_, frame));
    writer_->add_companion_png(side_pngs_.back(), finished);
  }
}

void MovieSink::close() {
  // A cancelled sequence may end before its first frame: an MP4 needs one, so none is written
  // (and a file already at the path is kept).
  if (mp4_ && added_ == 0) return;
  writer_->close();
}

namespace {

/// After a PNG sequence committed frames [first, first + delivered): the files of the pattern
/// that an earlier sequence left where this one would have written (up to `last`), or after
/// this one's end when it renders to the scene's last frame, so the directory holds no frame
/// of another render after the new ones. Frames before `first` are not this render's.
std::vector<fs::path> remove_older_frames(const fs::path& pattern, int first, int delivered,
                                          int last, int total) {
  std::vector<fs::path> removed;
  const int end = first + delivered;
  for (int n : MovieWriter::sequence_numbers(pattern)) {
    if (n < end || (n >= last && last < total)) continue;
    const fs::path file = MovieWriter::sequence_path(pattern, n);
    std::error_code ec;
    if (fs::is_regular_file(fs::symlink_status(file, ec)) && fs::remove(file, ec)) {
      removed.push_back(file);
    }
  }
  return removed;
}

}  // namespace

OutputKind output_kind(const fs::path& out) {
  if (MovieWriter::is_sequence_pattern(out)) {
    if (lower(out.extension().string()) != ".png") {
      throw Error(
          ErrorCategory::invalid_argument, "output",
          "a numbered frame sequence must be PNG (e.g. frames_%04d.png), got " + out.string());
    }
    return OutputKind::png_sequence;
  }
  // A name such as f_%04.png is a mistyped pattern far more often than a wanted file name.
  if (out.filename().string().find('%') != std::string::npos) {
    throw Error(ErrorCategory::invalid_argument, "output",
                "'%' in a file name must be exactly one integer conversion (%d, %Nd or %0Nd, N at "
                "most 2 digits), which names a PNG frame sequence such as frames_%04d.png; got " +
                    out.filename().string());
  }
  const std::string ext = lower(out.extension().string());
  if (ext == ".npy") return OutputKind::npy;
  if (ext == ".png") return OutputKind::png;
  if (ext == ".mp4") {
    if (!MovieWriter::mp4_supported()) {
      throw Error(ErrorCategory::unsupported, "output",
                  "this build of volren has no MP4 support (libav was not found when it was "
                  "configured); write a PNG sequence such as frames_%04d.png instead");
    }
    return OutputKind::mp4;
  }
  throw Error(ErrorCategory::invalid_argument, "output",
              "unsupported extension \"" + out.extension().string() + "\" of " + out.string() +
                  "; expected .npy (float32 H x W x 4), .png, .mp4 (animated scenes) or a PNG "
                  "pattern such as frames_%04d.png (animated scenes)");
}

fs::path default_output_path(const fs::path& scene_file, const Scene& scene) {
  const std::string stem = scene_file.stem().string();
  if (!scene.animation) return stem + ".png";
  return MovieWriter::mp4_supported() ? stem + ".mp4" : stem + "_%04d.png";
}

RenderFileReport render_file(Renderer& renderer, const Scene& scene, const fs::path& out,
                             const RenderFileOptions& options) {
  RenderFileReport report;
  require_image_size(scene);
  // Checked before the (possibly long) render; the writers still report anything else.
  report.kind = output_kind(out);
  report.total_frames = frame_count(scene);
  // A directory that is missing or not writable, or a target that is a directory.
  io_detail::check_output_target(out);
  const bool movie = report.kind == OutputKind::mp4 || report.kind == OutputKind::png_sequence;
  const SequenceOptions& seq = options.sequence;
  if (movie && !scene.animation) {
    throw Error(ErrorCategory::invalid_argument, "output",
                out.string() +
                    " is a movie but the scene has no \"animation\" (docs/animation.md); use "
                    ".png or .npy");
  }
  if (!movie && (seq.first != 0 || seq.last >= 0)) {
    throw Error(ErrorCategory::invalid_argument, "frames",
                "selects movie frames; for one frame of an image output give the frame");
  }
  if (!movie && options.frame != 0 && !scene.animation) {
    throw Error(ErrorCategory::invalid_argument, "frame",
                "the scene has no \"animation\" to pick a frame from");
  }
  const auto start = std::chrono::steady_clock::now();

  if (movie) {
    MovieSink sink(out, scene, seq.first);
    report.encoder = sink.writer().encoder();
    report.encoded_width = sink.writer().encoded_width();
    report.encoded_height = sink.writer().encoded_height();
    report.fps = sink.fps();
    if (seq.note && report.encoder == "mpeg4") {
      seq.note("no H.264 encoder in this libavcodec; writing MPEG-4 Part 2");
    }
    report.sequence = render_sequence(renderer, scene, sink, seq);
    const SequenceReport& r = report.sequence;
    if (report.kind == OutputKind::png_sequence && r.delivered > 0) {
      report.removed = remove_older_frames(out, r.first, r.delivered, r.last, report.total_frames);
    }
    report.written.push_back(out);
    report.written.insert(report.written.end(), sink.side_pngs().begin(), sink.side_pngs().end());
  } else {
    const Image image = render_frame(renderer, scene, options.frame);
    if (report.kind == OutputKind::npy) {
      write_npy(out, image);  // linear and unprocessed: "output" is for display
    } else {
      OutputOptions finish = scene.output;
      if (finish.normalize == Normalization::sequence) {
        if (seq.note) {
          seq.note(
              "one frame is normalized by its own range; sequence normalization applies "
              "to movies (output.png_frames)");
        }
        finish.normalize = Normalization::image;
      }
      write_display_png(out, finish_frame(image, finish));
    }
    report.written.push_back(out);
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace volren
