// Above one frame: the frames of a scene (animation and stereo applied), sequences of frames
// finished for display (SPEC §9, sequence normalization included) and handed to a sink, and
// whole renders of a scene into an image or movie file.
//
// Every front end (the command line, the MATLAB toolbox, the C++ API's users) renders scenes
// through these calls, so a rule about frames (which variant, how a sequence is normalized, what
// an interrupted movie keeps) exists once. Parameters are documented in docs/animation.md.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "volren/image.hpp"
#include "volren/image_ops.hpp"
#include "volren/movie.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace volren {

/// Frames of `scene`: the animation's frame count, 1 for a scene without "animation".
int frame_count(const Scene& scene);
/// Width of one frame: 2 W for side-by-side stereo, else W.
int frame_width(const Scene& scene);

/// Error(invalid_argument, "image") when `scene` has no image size (0 x 0: a scene file without
/// "image" whose size no front end set). render_frame and render_file call it first.
void require_image_size(const Scene& scene);

/// Frame `frame` of `scene` as rendered (linear, not finished): keyframed passes and camera when
/// the scene is animated, the stereo pair composed when it has "stereo". Errors of an animated
/// scene name the frame ("frame 12: ...").
Image render_frame(Renderer& renderer, const Scene& scene, int frame = 0);
/// As render_frame, reusing `out`'s storage when its size matches (a movie renders every frame
/// into one image).
void render_frame_into(Renderer& renderer, const Scene& scene, int frame, Image& out);

/// Where the finished frames of a sequence go, in frame order.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Frame `frame` (the scene's frame number), finished per the scene's "output".
  virtual void add(int frame, const Image& finished) = 0;
  /// After the last frame, also of a cancelled sequence: what was added is kept. A sequence
  /// that fails with an error does not call it.
  virtual void close() {}
  /// Whether the frames' alpha matters (a movie shows R, G, B only): frames kept for sequence
  /// normalization then take 4 floats a pixel instead of 3.
  virtual bool needs_alpha() const { return true; }
};

/// Keeps the finished frames in memory.
class ImageSink : public FrameSink {
 public:
  void add(int frame, const Image& finished) override;
  std::vector<int> numbers;  ///< frame numbers, in order
  std::vector<Image> frames;
};

/// A movie file: MP4 or a numbered PNG sequence (MovieWriter), plus the scene's
/// output.png_frames as PNGs of their own next to an MP4 (OUT_0120.png). The file is opened
/// when the sink is made, so a bad path fails before anything is rendered. Nothing appears at
/// the movie's names before close() succeeds: then the movie, the frames of a sequence and the
/// png_frames of the frames added are renamed into place together; a sink destroyed without
/// close() (a sequence that failed) leaves the files already there untouched, and close()
/// before the first frame of an MP4 writes none.
class MovieSink : public FrameSink {
 public:
  /// A movie of `scene`'s frames from `first_frame` on (numbering of a PNG sequence), at the
  /// scene's output.fps, else its animation's fps.
  MovieSink(const std::filesystem::path& path, const Scene& scene, int first_frame = 0);
  ~MovieSink() override;
  void add(int frame, const Image& finished) override;
  void close() override;
  bool needs_alpha() const override { return false; }

  const MovieWriter& writer() const { return *writer_; }
  double fps() const { return fps_; }
  /// Files written besides the movie (output.png_frames of an MP4).
  const std::vector<std::filesystem::path>& side_pngs() const { return side_pngs_; }

 private:
  std::filesystem::path path_;
  std::unique_ptr<MovieWriter> writer_;
  double fps_ = 24.0;
  bool mp4_ = false;
  int added_ = 0;
  std::vector<int> png_frames_;
  std::vector<std::filesystem::path> side_pngs_;
};

/// How a sequence-normalized sequence gets its range before the first frame is finished.
enum class SequenceStrategy {
  automatic,     ///< in_memory when the frames fit in the memory budget, else render_twice
  in_memory,     ///< frames kept in memory, finished on all cores once all are rendered
  render_twice,  ///< every frame rendered once for the range and again to be finished
};
const char* to_string(SequenceStrategy strategy) noexcept;

/// Where a sequence is: `done` of `total` frames of the current phase. Phases: "rendering"
/// (then "writing" when frames were kept for sequence normalization), or "pass 1/2" and
/// "pass 2/2" when every frame is rendered twice.
struct SequenceProgress {
  int done = 0;
  int total = 0;
  const char* phase = "rendering";
  double seconds = 0.0;  ///< since the sequence started
};

struct SequenceOptions {
  int first = 0;  ///< first frame (0-based)
  int last = -1;  ///< one past the last frame; -1: the scene's frame count
  /// Host bytes the frames kept for sequence normalization may take; 0: half of what volren
  /// may still allocate (volren/limits.hpp).
  std::size_t memory_budget = 0;
  SequenceStrategy strategy = SequenceStrategy::automatic;
  /// Threads that finish kept frames (normalize, gamma, complement); 0: the hardware's, at most
  /// 16. At most max_cpu_threads() (volren/renderer.hpp).
  unsigned finishing_threads = 0;
  /// Called after every frame of every phase, on the calling thread.
  std::function<void(const SequenceProgress&)> progress{};
  /// Polled between frames; true stops the sequence, keeping what it can (docs/animation.md).
  std::function<bool()> cancelled{};
  /// Notes for the user (e.g. "rendering each frame twice"); front ends print them.
  std::function<void(const std::string&)> note{};
};

struct SequenceReport {
  int first = 0, last = 0;  ///< the frames asked for, [first, last)
  int delivered = 0;        ///< frames handed to the sink (first, first + 1, ...)
  bool cancelled = false;
  SequenceStrategy strategy = SequenceStrategy::automatic;  ///< as used (sequence normalization)
  bool sequence_normalized = false;
  ColorRange range;             ///< the range the delivered frames were normalized with
  int range_frames = 0;         ///< frames that range was taken over
  double render_seconds = 0.0;  ///< until the last frame was rendered (both passes)
  double seconds = 0.0;         ///< the whole sequence, finishing and the sink included
};

/// Renders frames [first, last) of `scene`, finishes each per scene.output and hands it to
/// `sink`, then closes the sink. With sequence normalization the range is taken over the frames
/// rendered (all of them, or those rendered before a cancellation).
SequenceReport render_sequence(Renderer& renderer, const Scene& scene, FrameSink& sink,
                               const SequenceOptions& options = {});

// --- Scenes into files ---

enum class OutputKind {
  npy,           ///< float32 (H, W, 4), linear, unprocessed
  png,           ///< 8-bit RGB, finished per "output" (one frame: normalized by its own range)
  mp4,           ///< H.264 movie of an animated scene
  png_sequence,  ///< numbered PNGs (frames_%04d.png) of an animated scene
};

/// The kind of output `path` asks for, by extension; Error(invalid_argument, "output") for
/// anything else, Error(unsupported) for .mp4 in a build without libav.
OutputKind output_kind(const std::filesystem::path& path);

struct RenderFileOptions {
  /// Frames of a movie output (first/last), progress, cancellation, memory budget, notes.
  SequenceOptions sequence;
  /// The frame of an animated scene written to an image output (npy, png).
  int frame = 0;
};

struct RenderFileReport {
  OutputKind kind = OutputKind::png;
  SequenceReport sequence;  ///< movie outputs
  int total_frames = 1;     ///< frames the scene has
  double seconds = 0.0;     ///< rendering and writing
  std::string encoder;      ///< movie outputs: MovieWriter::encoder()
  int encoded_width = 0, encoded_height = 0;
  double fps = 0.0;
  std::vector<std::filesystem::path> written;  ///< files written, the output first
  /// PNG sequences: frames of an earlier sequence at the pattern that were removed, because
  /// this render wrote (or would have written, had it not been cancelled) those numbers, or
  /// because they come after its end and it rendered to the scene's last frame.
  std::vector<std::filesystem::path> removed;
};

/// The output `volren render` writes when it is given none (docs/animation.md): the scene
/// file's name with its extension replaced, in the current directory: NAME.png for a still,
/// NAME.mp4 for an animated scene, or NAME_%04d.png when this build has no MP4 support.
std::filesystem::path default_output_path(const std::filesystem::path& scene_file,
                                          const Scene& scene);

/// Renders `scene` into `path`: an image (.npy, .png) of one frame, or a movie (.mp4, a PNG
/// pattern) of an animated scene's frames. The target is checked first (its directory exists
/// and is writable; it is not a directory), before anything is rendered. A cancelled movie
/// keeps the frames delivered so far (report.sequence.cancelled); a PNG sequence that commits
/// frames removes the frames of an earlier sequence that would mix with them (report.removed).
RenderFileReport render_file(Renderer& renderer, const Scene& scene,
                             const std::filesystem::path& path,
                             const RenderFileOptions& options = {});

}  // namespace volren
