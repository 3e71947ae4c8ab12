// Movies: MP4 through libavformat/libavcodec (H.264, yuv420p) and numbered PNG sequences.
//
// The MP4 goes to a temporary of its own (io_detail::create_temporary) and is renamed over the
// target only after the trailer is written, like the other writers (src/io/atomic_file.hpp);
// the MP4 muxer seeks back to patch sizes, so the file is opened by libavformat itself rather
// than through AtomicFile. The frames of a PNG sequence, and the stills that belong to a movie
// (add_companion_png), wait in temporaries too and are renamed into place by close().
//
// Encoder choice: libx264 by name, then whatever libavcodec registers for H.264 (hardware
// encoders fail to open without their device and are skipped), and MPEG-4 Part 2 only when no
// H.264 encoder opens -- encoder() says which one was used so front ends can tell the user.
//
// Colour: RGB in [0, 1] -> RGB24 -> yuv420p with BT.709 coefficients, limited range, tagged in
// the stream so players convert back with the same matrix.
//
// libav logs to stderr by default; the library never prints, so a log callback keeps only the
// last error message, which goes into the Error thrown for the failing call.
#include "volren/movie.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/png_file.hpp"
#include "volren/error.hpp"
#include "volren/image_ops.hpp"

#if defined(VOLREN_HAVE_LIBAV)
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}
#include <cstdarg>
#endif

namespace volren {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail_io(const fs::path& path, const std::string& rule) {
  throw Error(ErrorCategory::io, path.string(), rule);
}

[[noreturn]] void fail_argument(const std::string& argument, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, argument, rule);
}

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// A parsed "%d" / "%0Nd" / "%Nd" in a file name: where it is and how wide the number is.
struct Pattern {
  std::size_t begin = 0;  ///< index of '%'
  std::size_t end = 0;    ///< one past 'd'
  int width = 0;
  bool zero_pad = false;
};

/// The single integer conversion of `name`, or false when it has none or anything else with '%'.
bool parse_pattern(const std::string& name, Pattern& out) {
  const std::size_t pct = name.find('%');
  if (pct == std::string::npos || name.find('%', pct + 1) != std::string::npos) return false;
  std::size_t i = pct + 1;
  Pattern p;
  p.begin = pct;
  if (i < name.size() && name[i] == '0') {
    p.zero_pad = true;
    ++i;
  }
  const std::size_t digits = i;
  while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])) && i - digits < 2) {
    p.width = p.width * 10 + (name[i] - '0');
    ++i;
  }
  if (i >= name.size() || name[i] != 'd') return false;
  p.end = i + 1;
  out = p;
  return true;
}

/// `number` as the pattern's conversion writes it (padded to its width).
std::string format_number(const Pattern& p, int number) {
  std::string digits = std::to_string(number);
  if (static_cast<int>(digits.size()) < p.width) {
    digits.insert(0, static_cast<std::size_t>(p.width) - digits.size(), p.zero_pad ? '0' : ' ');
  }
  return digits;
}

/// The frame number of file name `name` in the sequence of pattern file name `pattern` (parsed
/// as `p`): only names exactly as sequence_path() writes them.
std::optional<int> number_in(const std::string& pattern, const Pattern& p,
                             const std::string& name) {
  const std::string head = pattern.substr(0, p.begin);
  const std::string tail = pattern.substr(p.end);
  if (name.size() <= head.size() + tail.size() || name.compare(0, head.size(), head) != 0 ||
      name.compare(name.size() - tail.size(), tail.size(), tail) != 0) {
    return std::nullopt;
  }
  const std::string middle = name.substr(head.size(), name.size() - head.size() - tail.size());
  const std::size_t first_digit = middle.find_first_not_of(p.zero_pad ? '0' : ' ');
  const std::string digits =
      first_digit == std::string::npos ? std::string("0") : middle.substr(first_digit);
  if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) {
    return std::nullopt;
  }
  const int number = std::stoi(digits);
  if (format_number(p, number) != middle) return std::nullopt;
  return number;
}

inline std::uint8_t to_byte(float v) {
  const float c = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
  return static_cast<std::uint8_t>(std::lround(c * 255.0f));
}

/// RGB24 of `image` in a (padded_w x padded_h) buffer; extra columns and rows repeat the edge.
void to_rgb24(const Image& image, int padded_w, int padded_h, std::vector<std::uint8_t>& out) {
  out.resize(static_cast<std::size_t>(padded_w) * padded_h * 3);
  for (int y = 0; y < padded_h; ++y) {
    const int sy = std::min(y, image.height - 1);
    std::uint8_t* row = out.data() + static_cast<std::size_t>(y) * padded_w * 3;
    for (int x = 0; x < padded_w; ++x) {
      const float* p = image.pixel(std::min(x, image.width - 1), sy);
      row[3 * x + 0] = to_byte(p[0]);
      row[3 * x + 1] = to_byte(p[1]);
      row[3 * x + 2] = to_byte(p[2]);
    }
  }
}

#if defined(VOLREN_HAVE_LIBAV)

thread_local std::string t_last_av_error;

void av_log_to_string(void*, int level, const char* format, va_list args) {
  if (level > AV_LOG_ERROR) return;
  char line[512];
  std::vsnprintf(line, sizeof line, format, args);
  std::string s = line;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  if (!s.empty()) t_last_av_error = s;
}

void quiet_libav() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_callback(av_log_to_string); });
}

std::string av_message(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  std::string s = buf;
  if (!t_last_av_error.empty()) s += " (" + t_last_av_error + ")";
  return s;
}

#endif

/// Encodes and writes the PNGs of a frame sequence on worker threads, so
/// that a movie of many frames is not held up by zlib (an 800x500 frame takes
/// tens of milliseconds to compress). At most 2 * threads frames wait, so the
/// memory it holds stays bounded. Each frame goes to a temporary of its own
/// (io_detail::AtomicFile) that commit() renames into place with the others
/// when the sequence is closed, so the files of an earlier sequence are
/// replaced all at once or not at all. The first failure is kept and rethrown
/// by the next push(), wait() or commit(); the frames before the failing one
/// are complete.
class PngQueue {
 public:
  explicit PngQueue(unsigned threads) {
    for (unsigned i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
  ~PngQueue() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    work_ready_.notify_all();
    for (std::thread& t : workers_) t.join();  // the queued frames are written first
    // staged_ goes after this: uncommitted frames remove their temporaries.
  }
  PngQueue(const PngQueue&) = delete;
  PngQueue& operator=(const PngQueue&) = delete;

  /// Queues frame `index` (RGB24 rows) for `path`; blocks while the queue is full.
  void push(int index, fs::path path, int width, int height, std::vector<std::uint8_t> rgb) {
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [this] { return error_ || queue_.size() < 2 * workers_.size(); });
    if (error_) {
      // Let the frames in flight finish, so the error is the first failed frame's.
      idle_.wait(lock, [this] { return pending_ == 0; });
      std::rethrow_exception(error_);
    }
    queue_.push_back({index, std::move(path), width, height, std::move(rgb)});
    ++pending_;
    lock.unlock();
    work_ready_.notify_one();
  }

  /// Waits until every queued frame is written; rethrows the first failure.
  void wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return pending_ == 0; });
    if (error_) std::rethrow_exception(error_);
  }

  /// Waits like wait(), then renames every frame into place in frame order. A failed rename
  /// throws; the frames after it are not committed.
  void commit() {
    wait();
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::unique_ptr<io_detail::AtomicFile>& file : staged_) {
      if (file) file->commit();
    }
    staged_.clear();
  }

  /// Waits like wait() and returns how many frames from the first one are
  /// complete: `pushed`, or the index of the first failed frame.
  int written(int pushed) {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return pending_ == 0; });
    return error_ ? std::min(pushed, failed_index_) : pushed;
  }

 private:
  struct Job {
    int index;
    fs::path path;
    int width;
    int height;
    std::vector<std::uint8_t> rgb;
  };

  void work() {
    for (;;) {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stop_ and nothing left
      Job job = std::move(queue_.front());
      queue_.pop_front();
      const bool skip = static_cast<bool>(error_);  // after a failure, write no later frame
      lock.unlock();
      space_.notify_one();
      std::exception_ptr failure;
      std::unique_ptr<io_detail::AtomicFile> file;
      if (!skip) {
        try {
          // The sequence removed stale temporaries of all its frames once, when it was opened.
          file = std::make_unique<io_detail::AtomicFile>(job.path, false);
          io_detail::write_rgb_png(*file, job.width, job.height, 8, job.rgb.data(),
                                   io_detail::PngEffort::fast);
        } catch (...) {
          failure = std::current_exception();
          file.reset();
        }
      }
      lock.lock();
      if (failure && (!error_ || job.index < failed_index_)) {
        error_ = failure;
        failed_index_ = job.index;
      }
      if (file) {
        const auto at = static_cast<std::size_t>(job.index);
        if (staged_.size() <= at) staged_.resize(at + 1);
        staged_[at] = std::move(file);
      }
      --pending_;
      const bool idle = pending_ == 0;
      lock.unlock();
      if (failure) space_.notify_all();
      if (idle) idle_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable work_ready_;  ///< a job was queued, or stop_
  std::condition_variable space_;       ///< the queue has room, or a failure
  std::condition_variable idle_;        ///< pending_ reached 0
  std::deque<Job> queue_;
  /// Frames written and waiting for commit(), by index. Destroyed after the workers (declared
  /// before them) and removing their temporaries unless committed.
  std::vector<std::unique_ptr<io_detail::AtomicFile>> staged_;
  int pending_ = 0;  ///< queued or being written
  std::exception_ptr error_;
  int failed_index_ = 0;
  bool stop_ = false;
  std::vector<std::thread> workers_;  // last: started after the state above exists
};

/// Worker threads for a PNG sequence: the hardware threads, at most 8.
unsigned png_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return std::clamp(n, 1u, 8u);
}

}  // namespace

void write_display_png(const fs::path& path, const Image& image) {
  validate_image(image);
  std::vector<std::uint8_t> pixels;
  to_rgb24(image, image.width, image.height, pixels);
  io_detail::write_rgb_png(path, image.width, image.height, 8, pixels.data());
}

struct MovieWriter::Impl {
  fs::path path;
  int width = 0;
  int height = 0;
  MovieOptions options;
  int frames = 0;
  bool closed = false;
  bool sequence = false;
  int padded_w = 0;
  int padded_h = 0;
  std::string encoder_name;
  std::vector<std::uint8_t> rgb;
  std::unique_ptr<PngQueue> pngs;  ///< PNG sequences: the frames being written
  /// add_companion_png's files, written and waiting for close(); their temporaries are removed
  /// unless committed.
  std::vector<std::unique_ptr<io_detail::AtomicFile>> companions;

  /// Renames the companion PNGs into place, after the movie itself.
  void commit_companions() {
    for (std::unique_ptr<io_detail::AtomicFile>& file : companions) file->commit();
    companions.clear();
  }

#if defined(VOLREN_HAVE_LIBAV)
  fs::path temporary;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  bool file_open = false;

  ~Impl() { release(true); }

  /// Frees everything; removes the temporary unless it became the target.
  void release(bool remove_temporary) {
    if (sws != nullptr) sws_freeContext(sws);
    sws = nullptr;
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (file_open) avio_closep(&format->pb);
      file_open = false;
      avformat_free_context(format);
      format = nullptr;
    }
    if (remove_temporary && !temporary.empty()) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
    }
  }

  [[noreturn]] void fail_av(const std::string& call, int code) {
    const std::string message = call + " failed: " + av_message(code);
    release(true);
    closed = true;
    fail_io(path, message);
  }

  [[noreturn]] void fail_plain(const std::string& message) {
    release(true);
    closed = true;
    fail_io(path, message);
  }

  /// A context for `c` opened with our settings, or nullptr (with `error` set) when it won't open.
  AVCodecContext* try_open(const AVCodec* c, std::string& error) {
    AVCodecContext* ctx = avcodec_alloc_context3(c);
    if (ctx == nullptr) {
      error = "avcodec_alloc_context3 failed";
      return nullptr;
    }
    const AVRational rate = av_d2q(options.fps, 1000000);
    ctx->width = padded_w;
    ctx->height = padded_h;
    ctx->pix_fmt = AV_PIX_FMT_YUV420P;
    ctx->framerate = rate;
    ctx->time_base = av_inv_q(rate);
    ctx->gop_size = std::max(1, static_cast<int>(std::lround(options.fps)) * 2);
    ctx->color_range = AVCOL_RANGE_MPEG;
    ctx->colorspace = AVCOL_SPC_BT709;
    ctx->color_primaries = AVCOL_PRI_BT709;
    ctx->color_trc = AVCOL_TRC_IEC61966_2_1;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) ctx->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* opts = nullptr;
    if (std::strcmp(c->name, "libx264") == 0) {
      av_dict_set(&opts, "crf", std::to_string(options.crf).c_str(), 0);
      av_dict_set(&opts, "preset", "medium", 0);
    } else {
      // Other encoders have no crf; a generous bit rate keeps thin structures visible.
      ctx->bit_rate =
          std::max<std::int64_t>(2000000, static_cast<std::int64_t>(padded_w) * padded_h * 4 *
                                              static_cast<std::int64_t>(std::ceil(options.fps)));
    }
    t_last_av_error.clear();
    const int rc = avcodec_open2(ctx, c, &opts);
    av_dict_free(&opts);
    if (rc < 0) {
      error = std::string(c->name) + ": " + av_message(rc);
      avcodec_free_context(&ctx);
      return nullptr;
    }
    return ctx;
  }

  void open_mp4() {
    quiet_libav();
    temporary = io_detail::create_temporary(path);
    const std::string tmp = temporary.string();
    t_last_av_error.clear();
    int rc = avformat_alloc_output_context2(&format, nullptr, "mp4", tmp.c_str());
    if (rc < 0 || format == nullptr) fail_av("avformat_alloc_output_context2", rc);

    std::vector<const AVCodec*> candidates;
    if (const AVCodec* x264 = avcodec_find_encoder_by_name("libx264")) candidates.push_back(x264);
    if (const AVCodec* h264 = avcodec_find_encoder(AV_CODEC_ID_H264)) {
      if (std::find(candidates.begin(), candidates.end(), h264) == candidates.end()) {
        candidates.push_back(h264);
      }
    }
    std::string errors;
    for (const AVCodec* c : candidates) {
      std::string error;
      codec = try_open(c, error);
      if (codec != nullptr) break;
      errors += (errors.empty() ? "" : "; ") + error;
    }
    if (codec == nullptr) {
      // No H.264 encoder opens: MPEG-4 Part 2 plays nearly everywhere and ships with libavcodec.
      if (const AVCodec* mpeg4 = avcodec_find_encoder(AV_CODEC_ID_MPEG4)) {
        std::string error;
        codec = try_open(mpeg4, error);
        if (codec == nullptr) errors += (errors.empty() ? "" : "; ") + error;
      }
    }
    if (codec == nullptr) {
      fail_plain("no H.264 or MPEG-4 encoder could be opened" +
                 (errors.empty() ? std::string() : " (" + errors + ")"));
    }
    encoder_name = codec->codec->name;

    stream = avformat_new_stream(format, nullptr);
    if (stream == nullptr) fail_plain("avformat_new_stream failed");
    stream->time_base = codec->time_base;
    stream->avg_frame_rate = codec->framerate;
    rc = avcodec_parameters_from_context(stream->codecpar, codec);
    if (rc < 0) fail_av("avcodec_parameters_from_context", rc);

    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (frame == nullptr || packet == nullptr) fail_plain("cannot allocate frame buffers");
    frame->format = codec->pix_fmt;
    frame->width = padded_w;
    frame->height = padded_h;
    frame->color_range = codec->color_range;
    frame->colorspace = codec->colorspace;
    frame->color_primaries = codec->color_primaries;
    frame->color_trc = codec->color_trc;
    rc = av_frame_get_buffer(frame, 0);
    if (rc < 0) fail_av("av_frame_get_buffer", rc);

    sws =
        sws_getContext(padded_w, padded_h, AV_PIX_FMT_RGB24, padded_w, padded_h, AV_PIX_FMT_YUV420P,
                       SWS_BICUBIC | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
    if (sws == nullptr) fail_plain("sws_getContext (RGB24 -> yuv420p) failed");
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    // RGB input is full range; the output is limited ("MPEG") range as tagged above.
    rc = sws_setColorspaceDetails(sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    if (rc < 0) fail_av("sws_setColorspaceDetails", rc);

    t_last_av_error.clear();
    rc = avio_open(&format->pb, tmp.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) fail_av("avio_open (" + tmp + ")", rc);
    file_open = true;
    rc = avformat_write_header(format, nullptr);
    if (rc < 0) fail_av("avformat_write_header", rc);
  }

  /// Sends `f` (nullptr = flush) and writes every packet the encoder returns.
  void encode(AVFrame* f) {
    t_last_av_error.clear();
    int rc = avcodec_send_frame(codec, f);
    if (rc < 0) fail_av("avcodec_send_frame", rc);
    for (;;) {
      rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      if (rc < 0) fail_av("avcodec_receive_packet", rc);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(format, packet);  // takes the packet's reference
      if (rc < 0) fail_av("av_interleaved_write_frame", rc);
    }
  }

  void add_mp4(const Image& image) {
    to_rgb24(image, padded_w, padded_h, rgb);
    // libswscale's SIMD loaders read up to 16 bytes past the last pixel (found by valgrind in
    // scripts/leakcheck): give the input FFmpeg's padding.
    rgb.resize(rgb.size() + AV_INPUT_BUFFER_PADDING_SIZE, 0);
    int rc = av_frame_make_writable(frame);
    if (rc < 0) fail_av("av_frame_make_writable", rc);
    const std::uint8_t* src[1] = {rgb.data()};
    const int stride[1] = {3 * padded_w};
    sws_scale(sws, src, stride, 0, padded_h, frame->data, frame->linesize);
    frame->pts = frames;
    encode(frame);
  }

  void close_mp4() {
    encode(nullptr);
    t_last_av_error.clear();
    int rc = av_write_trailer(format);
    if (rc < 0) fail_av("av_write_trailer", rc);
    rc = avio_closep(&format->pb);
    file_open = false;
    if (rc < 0) fail_av("avio_close", rc);
    try {
      io_detail::rename_over(temporary, path);
    } catch (const Error&) {
      release(true);
      closed = true;
      throw;
    }
    temporary.clear();
    release(false);
  }
#else
  void open_mp4() {
    throw Error(ErrorCategory::unsupported, path.string(),
                "this build has no MP4 support (libavcodec/libavformat were not found when it was "
                "configured); write a PNG sequence such as frame_%04d.png instead");
  }
  void add_mp4(const Image&) {}
  void close_mp4() {}
#endif
};

MovieWriter::MovieWriter(const fs::path& path, int width, int height, double fps)
    : MovieWriter(path, width, height, MovieOptions{fps, 0, 18}) {}

MovieWriter::MovieWriter(const fs::path& path, int width, int height, const MovieOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (width < 1 || height < 1) {
    fail_argument("width", "movie frame size must be >= 1x1, got " + std::to_string(width) + "x" +
                               std::to_string(height));
  }
  if (!std::isfinite(options.fps) || !(options.fps > 0.0) || options.fps > 1000.0) {
    fail_argument("fps", "must be finite and in (0, 1000], got " + std::to_string(options.fps));
  }
  if (options.first_number < 0) {
    fail_argument("first_number", "must be >= 0, got " + std::to_string(options.first_number));
  }
  if (options.crf < 0 || options.crf > 51) {
    fail_argument("crf", "must be in [0, 51], got " + std::to_string(options.crf));
  }
  Impl& m = *impl_;
  m.path = path;
  m.width = width;
  m.height = height;
  m.options = options;
  io_detail::check_output_target(path);
  if (is_sequence_pattern(path)) {
    if (lower_extension(path) != ".png") {
      fail_argument("path", "a numbered frame sequence must be PNG (e.g. frame_%04d.png), got " +
                                path.string());
    }
    m.sequence = true;
    m.encoder_name = "png";
    m.padded_w = width;
    m.padded_h = height;
    // Frames of this pattern that a killed process left as temporaries, once for all frames.
    const std::string name = path.filename().string();
    Pattern p;
    parse_pattern(name, p);
    io_detail::remove_stale_temporaries(path.parent_path(), [&](const std::string& other) {
      return number_in(name, p, other).has_value();
    });
    m.pngs = std::make_unique<PngQueue>(png_threads());
    return;
  }
  if (path.filename().string().find('%') != std::string::npos) {
    fail_argument("path",
                  "holds '%' but not one integer conversion such as %04d: " + path.string());
  }
  if (lower_extension(path) != ".mp4") {
    fail_argument("path",
                  "movies are .mp4 or a PNG pattern such as frame_%04d.png, got " + path.string());
  }
  m.padded_w = width + (width & 1);
  m.padded_h = height + (height & 1);
  m.open_mp4();
}

MovieWriter::~MovieWriter() = default;

void MovieWriter::add_frame(const Image& frame) {
  Impl& m = *impl_;
  if (m.closed) fail_io(m.path, "add_frame after close (or after a failed write)");
  validate_image(frame, "frame");
  if (frame.width != m.width || frame.height != m.height) {
    fail_argument("frame", "is " + std::to_string(frame.width) + "x" +
                               std::to_string(frame.height) + " but the movie is " +
                               std::to_string(m.width) + "x" + std::to_string(m.height));
  }
  if (m.sequence) {
    std::vector<std::uint8_t> pixels;
    to_rgb24(frame, frame.width, frame.height, pixels);
    m.pngs->push(m.frames, sequence_path(m.path, m.options.first_number + m.frames), frame.width,
                 frame.height, std::move(pixels));
  } else {
    m.add_mp4(frame);
  }
  ++m.frames;
}

void MovieWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  if (!m.sequence) {
    if (m.frames == 0) {
      m.closed = true;
#if defined(VOLREN_HAVE_LIBAV)
      m.release(true);
#endif
      fail_io(m.path, "a movie needs at least one frame; nothing was written");
    }
    m.close_mp4();
  } else {
    m.closed = true;  // whether or not the queued frames are written
    m.pngs->commit();
  }
  m.closed = true;
  m.commit_companions();
}

void MovieWriter::add_companion_png(const fs::path& path, const Image& image) {
  Impl& m = *impl_;
  if (m.closed) fail_io(path, "add_companion_png after close (or after a failed write)");
  validate_image(image);
  std::vector<std::uint8_t> pixels;
  to_rgb24(image, image.width, image.height, pixels);
  auto file = std::make_unique<io_detail::AtomicFile>(path);
  io_detail::write_rgb_png(*file, image.width, image.height, 8, pixels.data());
  m.companions.push_back(std::move(file));
}

int MovieWriter::frames_written() const {
  const Impl& m = *impl_;
  return m.pngs ? m.pngs->written(m.frames) : m.frames;
}
std::string MovieWriter::encoder() const { return impl_->encoder_name; }
int MovieWriter::encoded_width() const { return impl_->padded_w; }
int MovieWriter::encoded_height() const { return impl_->padded_h; }

bool MovieWriter::is_sequence_pattern(const fs::path& path) {
  Pattern p;
  return parse_pattern(path.filename().string(), p);
}

fs::path MovieWriter::sequence_path(const fs::path& pattern, int number) {
  const std::string name = pattern.filename().string();
  Pattern p;
  if (!parse_pattern(name, p)) {
    fail_argument("pattern", "needs one integer conversion such as %04d, got " + name);
  }
  if (number < 0) fail_argument("number", "must be >= 0, got " + std::to_string(number));
  return pattern.parent_path() /
         (name.substr(0, p.begin) + format_number(p, number) + name.substr(p.end));
}

std::vector<int> MovieWriter::sequence_numbers(const fs::path& pattern) {
  const std::string name = pattern.filename().string();
  Pattern p;
  if (!parse_pattern(name, p)) {
    fail_argument("pattern", "needs one integer conversion such as %04d, got " + name);
  }
  std::vector<int> numbers;
  std::error_code ec;
  const fs::path dir = pattern.parent_path().empty() ? fs::path(".") : pattern.parent_path();
  for (fs::directory_iterator it(dir, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    if (const std::optional<int> n = number_in(name, p, it->path().filename().string())) {
      numbers.push_back(*n);
    }
  }
  std::sort(numbers.begin(), numbers.end());
  return numbers;
}

bool MovieWriter::mp4_supported() {
#if defined(VOLREN_HAVE_LIBAV)
  return true;
#else
  return false;
#endif
}

}  // namespace volren
