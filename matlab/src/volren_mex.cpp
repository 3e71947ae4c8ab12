// volren_mex: the one MEX entry point of the MATLAB / GNU Octave toolbox (matlab/*.m).
//
//   out = volren_mex(COMMAND, args...)
//
// dispatches on COMMAND (the table in dispatch() lists them all). It is a thin layer over the
// C++ API: renderers and movie writers live in tables here and MATLAB holds them by uint64
// handles, which are looked up (never cast to pointers), so a stale or made-up handle is an
// error, not a crash.
//
// Volumes are never copied on the way in. A MATLAB Volume object carries a uint64 Id and a
// Version that its set.Data method bumps; its Data array is passed as a plain argument (shared,
// not copied, by MATLAB and Octave) and mirrored here by one borrowed volren::Volume per Id.
// That view is kept between calls and reused while (data pointer, dims, class) are unchanged,
// so the renderer's caches, which key on the view's identity and version, see an unchanged
// volume and upload nothing. A new Version in the same memory marks the view changed (one
// re-upload, same identity); a new Version in new memory -- the usual case, since MATLAB copies
// an array on an indexed assignment -- makes a new view (one upload of the new identity). The
// view points into memory MATLAB owns; it is only ever used during a call that received that
// very array, and Volume's destructor drops it ('forget').
//
// Inputs are read-only: nothing here writes through the data pointer of an argument.
//
// Errors: every C++ exception is caught in mexFunction and turned into a MATLAB error with an
// identifier (volren::Error categories become volren:invalidArgument, volren:io, ...). The
// identifier and message are kept and mexErrMsgIdAndTxt is called after the catch block,
// because Octave implements mexErrMsgIdAndTxt itself with a C++ exception that a surrounding
// catch would swallow. Renderer warnings become MATLAB warnings volren:<code in camelCase>.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mex.h"
#include "volren/camera.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/illumination.hpp"
#include "volren/image.hpp"
#include "volren/limits.hpp"
#include "volren/movie.hpp"
#include "volren/pass.hpp"
#include "volren/phantom.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/stereo.hpp"
#include "volren/volume.hpp"
#include "volren/volume_ops.hpp"

namespace {

using volren::Error;
using volren::ErrorCategory;

[[noreturn]] void invalid(const std::string& argument, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, argument, rule);
}

// "invalid_argument" -> "invalidArgument": the identifier form MATLAB uses.
std::string camel_case(const std::string& code) {
  std::string out;
  bool upper = false;
  for (char c : code) {
    if (c == '_' || c == '-' || c == ' ') {
      upper = !out.empty();
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out.empty() ? std::string("unknown") : out;
}

std::string error_identifier(ErrorCategory category) {
  return "volren:" + camel_case(volren::to_string(category));
}

// ---------------------------------------------------------------------------------------------
// Reading arguments. Every reader names the argument in its error.

std::string class_of(const mxArray* a) { return a == nullptr ? "nothing" : mxGetClassName(a); }

bool is_real_array(const mxArray* a) {
  return a != nullptr && (mxIsNumeric(a) || mxIsLogical(a)) && !mxIsComplex(a) && !mxIsSparse(a);
}

template <class T>
void append_as_double(const mxArray* a, std::vector<double>& out) {
  const T* p = static_cast<const T*>(mxGetData(a));
  const std::size_t n = mxGetNumberOfElements(a);
  out.reserve(out.size() + n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<double>(p[i]));
}

// All elements of a real numeric or logical array, as doubles, in MATLAB's (column-major) order.
std::vector<double> doubles(const mxArray* a, const std::string& name) {
  if (!is_real_array(a)) {
    invalid(name, "must be a real, non-sparse numeric array, got " + class_of(a) +
                      (a != nullptr && mxIsComplex(a) ? " (complex)" : ""));
  }
  std::vector<double> out;
  if (mxGetNumberOfElements(a) == 0) return out;
  switch (mxGetClassID(a)) {
    case mxDOUBLE_CLASS:
      append_as_double<double>(a, out);
      break;
    case mxSINGLE_CLASS:
      append_as_double<float>(a, out);
      break;
    case mxINT8_CLASS:
      append_as_double<std::int8_t>(a, out);
      break;
    case mxUINT8_CLASS:
      append_as_double<std::uint8_t>(a, out);
      break;
    case mxINT16_CLASS:
      append_as_double<std::int16_t>(a, out);
      break;
    case mxUINT16_CLASS:
      append_as_double<std::uint16_t>(a, out);
      break;
    case mxINT32_CLASS:
      append_as_double<std::int32_t>(a, out);
      break;
    case mxUINT32_CLASS:
      append_as_double<std::uint32_t>(a, out);
      break;
    case mxINT64_CLASS:
      append_as_double<std::int64_t>(a, out);
      break;
    case mxUINT64_CLASS:
      append_as_double<std::uint64_t>(a, out);
      break;
    case mxLOGICAL_CLASS:
      append_as_double<mxLogical>(a, out);
      break;
    default:
      invalid(name, "has unsupported class " + class_of(a));
  }
  return out;
}

// Exactly `count` finite values.
std::vector<double> finite_values(const mxArray* a, const std::string& name, std::size_t count) {
  std::vector<double> v = doubles(a, name);
  if (v.size() != count) {
    invalid(name,
            "must have " + std::to_string(count) + " elements, got " + std::to_string(v.size()));
  }
  for (double x : v) {
    if (!std::isfinite(x)) invalid(name, "must be finite, got " + std::to_string(x));
  }
  return v;
}

double scalar(const mxArray* a, const std::string& name) {
  return finite_values(a, name, 1).front();
}

int positive_int(const mxArray* a, const std::string& name) {
  const double v = scalar(a, name);
  if (v < 1 || v > 2147483647.0 || v != std::floor(v)) {
    invalid(name, "must be a positive integer, got " + std::to_string(v));
  }
  return static_cast<int>(v);
}

std::string text(const mxArray* a, const std::string& name) {
  if (a == nullptr || !mxIsChar(a) || (mxGetM(a) > 1 && mxGetNumberOfElements(a) > 0)) {
    invalid(name, "must be a character row vector, got " + class_of(a));
  }
  char* s = mxArrayToString(a);
  if (s == nullptr) invalid(name, "could not be read as text");
  std::string out(s);
  mxFree(s);
  return out;
}

std::uint64_t uint64_scalar(const mxArray* a, const std::string& name) {
  if (a == nullptr || mxGetClassID(a) != mxUINT64_CLASS || mxGetNumberOfElements(a) != 1 ||
      mxIsComplex(a)) {
    invalid(name, "must be a uint64 scalar (a handle made by volren_mex), got " + class_of(a));
  }
  return *static_cast<const std::uint64_t*>(mxGetData(a));
}

const mxArray* field(const mxArray* s, const char* name, const std::string& at) {
  if (s == nullptr || !mxIsStruct(s) || mxGetNumberOfElements(s) != 1) {
    invalid(at, "must be a scalar struct, got " + class_of(s));
  }
  const mxArray* f = mxGetField(s, 0, name);
  if (f == nullptr) invalid(at + "." + name, "is missing");
  return f;
}

const mxArray* arg(int nrhs, const mxArray* prhs[], int i, const std::string& command,
                   const char* what) {
  if (i >= nrhs) {
    invalid(what, "missing: volren_mex('" + command + "') needs argument " + std::to_string(i + 2) +
                      " (" + what + ")");
  }
  return prhs[i];
}

void need_outputs(int nlhs, int max, const std::string& command) {
  if (nlhs > max) {
    invalid("outputs", "volren_mex('" + command + "') returns at most " + std::to_string(max) +
                           " outputs, " + std::to_string(nlhs) + " requested");
  }
}

// Dims of a volume array: at most three non-singleton dimensions, each >= 1.
volren::Dims volume_dims(const mxArray* a, const std::string& name) {
  const mwSize nd = mxGetNumberOfDimensions(a);
  const mwSize* d = mxGetDimensions(a);
  for (mwSize i = 3; i < nd; ++i) {
    if (d[i] != 1) invalid(name, "must have at most 3 dimensions, got " + std::to_string(nd));
  }
  volren::Dims dims{static_cast<std::size_t>(d[0]), nd > 1 ? static_cast<std::size_t>(d[1]) : 1,
                    nd > 2 ? static_cast<std::size_t>(d[2]) : 1};
  if (dims.x == 0 || dims.y == 0 || dims.z == 0) invalid(name, "must not be empty");
  return dims;
}

volren::Volume borrow_array(const mxArray* a, const std::string& name) {
  if (!is_real_array(a)) {
    invalid(name, "must be a real, non-sparse numeric array, got " + class_of(a));
  }
  const volren::Dims dims = volume_dims(a, name);
  const std::size_t n = mxGetNumberOfElements(a);
  switch (mxGetClassID(a)) {
    case mxSINGLE_CLASS:
      return volren::Volume::borrow(dims, static_cast<const float*>(mxGetData(a)), n);
    case mxUINT16_CLASS:
      return volren::Volume::borrow(dims, static_cast<const std::uint16_t*>(mxGetData(a)), n);
    case mxUINT8_CLASS:
      return volren::Volume::borrow(dims, static_cast<const std::uint8_t*>(mxGetData(a)), n);
    default:
      invalid(name,
              "must be single, uint8 or uint16 (Volume converts other types), got " + class_of(a));
  }
}

// ---------------------------------------------------------------------------------------------
// Writing outputs.

// mwSize is signed in Octave and unsigned in MATLAB.
constexpr mwSize mw(std::size_t n) { return static_cast<mwSize>(n); }

mxArray* numeric_array(std::span<const mwSize> dims, mxClassID cls) {
  mxArray* a = mxCreateNumericArray(dims.size(), dims.data(), cls, mxREAL);
  if (a == nullptr) throw Error(ErrorCategory::out_of_host_memory, "output", "allocation failed");
  return a;
}

mxArray* double_scalar(double v) { return mxCreateDoubleScalar(v); }

mxArray* uint64_value(std::uint64_t v) {
  const mwSize dims[2] = {1, 1};
  mxArray* a = numeric_array(dims, mxUINT64_CLASS);
  *static_cast<std::uint64_t*>(mxGetData(a)) = v;
  return a;
}

mxArray* string_array(const std::string& s) { return mxCreateString(s.c_str()); }

mxArray* cell_of_strings(const std::vector<std::string>& items, bool column) {
  mxArray* c = column ? mxCreateCellMatrix(items.size(), 1) : mxCreateCellMatrix(1, items.size());
  for (std::size_t i = 0; i < items.size(); ++i) mxSetCell(c, i, string_array(items[i]));
  return c;
}

mxClassID class_for(volren::SampleType type) {
  switch (type) {
    case volren::SampleType::uint8:
      return mxUINT8_CLASS;
    case volren::SampleType::uint16:
      return mxUINT16_CLASS;
    case volren::SampleType::float32:
      break;
  }
  return mxSINGLE_CLASS;
}

// An [nx ny nz] array of the volume's own class holding a copy of its samples (x fastest is
// MATLAB's column-major order, so it is one memcpy).
mxArray* array_from_volume(const volren::Volume& v) {
  const volren::Dims d = v.dims();
  const mwSize dims[3] = {mw(d.x), mw(d.y), mw(d.z)};
  mxArray* a = numeric_array(dims, class_for(v.type()));
  std::memcpy(mxGetData(a), v.data(), v.bytes());
  return a;
}

// ---------------------------------------------------------------------------------------------
// State kept between calls.

struct CachedVolume {
  double version;
  const void* data;
  mxClassID cls;
  volren::Dims dims;
  volren::Volume volume;
};

struct RendererState {
  explicit RendererState(volren::RendererOptions options) : renderer(options) {}
  volren::Renderer renderer;
  /// Version of each MATLAB Volume (by Id) as last rendered: a render that finds a volume
  /// new or at another version counts one volume update -- what a GPU backend uploads.
  std::unordered_map<std::uint64_t, double> rendered_versions;
  std::uint64_t volume_updates = 0;
  std::uint64_t frames = 0;
};

struct State {
  std::unordered_map<std::uint64_t, CachedVolume> volumes;
  std::map<std::uint64_t, std::unique_ptr<RendererState>> renderers;
  std::map<std::uint64_t, std::unique_ptr<volren::MovieWriter>> movies;
  std::uint64_t next_id = 0;
  std::uint64_t borrows = 0;  ///< views made (first use, or a new Version in new memory)
  std::uint64_t marks = 0;    ///< views marked changed (a new Version in the same memory)
  std::vector<volren::Warning> warnings;  ///< raised as MATLAB warnings when the call ends
};

State& state() {
  static State s;
  return s;
}

void clear_state() {
  State& s = state();
  s.movies.clear();  // a writer destroyed without close() removes its temporary file
  s.renderers.clear();
  s.volumes.clear();
}

// Ids and handles start from a clock-derived value so that a handle or Id kept by MATLAB from
// before the MEX file was cleared and reloaded does not name a new object.
std::uint64_t fresh_id() {
  State& s = state();
  if (s.next_id == 0) {
    const auto ns = std::chrono::steady_clock::now().time_since_epoch().count();
    s.next_id = ((static_cast<std::uint64_t>(ns) & 0xffffffu) << 32) + 1;
  }
  return s.next_id++;
}

RendererState& renderer_for(const mxArray* a) {
  const std::uint64_t h = uint64_scalar(a, "handle");
  auto it = state().renderers.find(h);
  if (it == state().renderers.end()) {
    invalid("handle", "is not a live renderer (it was deleted, or the MEX file was reloaded)");
  }
  return *it->second;
}

volren::MovieWriter& movie_for(const mxArray* a) {
  const std::uint64_t h = uint64_scalar(a, "handle");
  auto it = state().movies.find(h);
  if (it == state().movies.end()) invalid("handle", "is not an open movie writer");
  return *it->second;
}

volren::Volume resolve_volume(std::uint64_t id, double version, const mxArray* data,
                              const std::string& name) {
  if (!is_real_array(data)) {
    invalid(name, "must be a real, non-sparse numeric array, got " + class_of(data));
  }
  const volren::Dims dims = volume_dims(data, name);
  State& s = state();
  auto it = s.volumes.find(id);
  if (it != s.volumes.end() && it->second.data == mxGetData(data) &&
      it->second.cls == mxGetClassID(data) && it->second.dims == dims) {
    CachedVolume& cached = it->second;
    if (cached.version != version) {
      // The same memory with new contents (MATLAB reuses an array it alone holds, e.g.
      // d = v.Data; v.Data = 0; d(k) = x; v.Data = d): the view and its identity stay, and the
      // new version makes the renderer upload it again -- into the arrays it already has.
      cached.volume.mark_changed();
      cached.version = version;
      ++s.marks;
    }
    return cached.volume;
  }
  volren::Volume v = borrow_array(data, name);
  s.volumes.insert_or_assign(id,
                             CachedVolume{version, mxGetData(data), mxGetClassID(data), dims, v});
  ++s.borrows;
  return v;
}

// ---------------------------------------------------------------------------------------------
// Commands.

struct Call {
  std::string command;
  int nlhs;
  mxArray** plhs;
  int nrhs;  ///< arguments after the command
  const mxArray** prhs;

  const mxArray* at(int i, const char* what) const { return arg(nrhs, prhs, i, command, what); }
  void outputs(int max) const { need_outputs(nlhs, max, command); }
  void inputs(int max) const {
    if (nrhs > max) {
      invalid("arguments", "volren_mex('" + command + "') takes at most " + std::to_string(max) +
                               " arguments after the command, got " + std::to_string(nrhs));
    }
  }
};

void cmd_new_id(const Call& c) {
  c.inputs(0);
  c.outputs(1);
  c.plhs[0] = uint64_value(fresh_id());
}

void cmd_forget(const Call& c) {
  c.inputs(1);
  c.outputs(0);
  state().volumes.erase(uint64_scalar(c.at(0, "id"), "id"));
}

void cmd_new(const Call& c) {
  c.inputs(2);
  c.outputs(1);
  volren::RendererOptions options;
  if (c.nrhs >= 1)
    options.backend = volren::parse_backend(text(c.at(0, "backend"), "Backend"), "Backend");
  if (c.nrhs >= 2) {
    const double t = scalar(c.at(1, "threads"), "threads");
    if (t < 0 || t != std::floor(t) || t > 4096) {
      invalid("threads", "must be an integer in [0, 4096] (0 = all), got " + std::to_string(t));
    }
    options.threads = static_cast<int>(t);
  }
  auto rs = std::make_unique<RendererState>(options);
  rs->renderer.set_warning_handler([](const volren::Warning& w) { state().warnings.push_back(w); });
  const std::uint64_t h = fresh_id();
  state().renderers.emplace(h, std::move(rs));
  c.plhs[0] = uint64_value(h);
}

void cmd_delete(const Call& c) {
  c.inputs(1);
  c.outputs(0);
  state().renderers.erase(uint64_scalar(c.at(0, "handle"), "handle"));
}

void cmd_mem_clear(const Call& c) {
  c.inputs(1);
  c.outputs(0);
  renderer_for(c.at(0, "handle")).renderer.release();
}

mxArray* resident_volumes(const std::vector<volren::ResidentVolume>& list) {
  const char* names[] = {"id", "version", "dims", "type", "bytes", "roles"};
  mxArray* s = mxCreateStructMatrix(1, list.size(), 6, names);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const volren::ResidentVolume& v = list[i];
    mxSetField(s, i, "id", double_scalar(static_cast<double>(v.id)));
    mxSetField(s, i, "version", double_scalar(static_cast<double>(v.version)));
    mxArray* dims = mxCreateDoubleMatrix(1, 3, mxREAL);
    double* d = mxGetPr(dims);
    d[0] = static_cast<double>(v.dims.x);
    d[1] = static_cast<double>(v.dims.y);
    d[2] = static_cast<double>(v.dims.z);
    mxSetField(s, i, "dims", dims);
    mxSetField(s, i, "type", string_array(volren::to_string(v.type)));
    mxSetField(s, i, "bytes", double_scalar(static_cast<double>(v.bytes)));
    mxSetField(s, i, "roles", cell_of_strings(v.roles, false));
  }
  return s;
}

void cmd_mem_info(const Call& c) {
  c.inputs(1);
  c.outputs(1);
  RendererState& rs = renderer_for(c.at(0, "handle"));
  const volren::MemoryReport r = rs.renderer.memory_report();
  const char* names[] = {"backend",       "device",      "uploadCount",     "uploadBytes",
                         "residentBytes", "bufferBytes", "deviceFreeBytes", "deviceTotalBytes",
                         "volumeUpdates", "frames",      "borrows",         "marks",
                         "cachedVolumes", "volumes"};
  constexpr int kFields = sizeof(names) / sizeof(names[0]);
  mxArray* s = mxCreateStructMatrix(1, 1, kFields, names);
  mxSetField(s, 0, "backend", string_array(volren::to_string(rs.renderer.backend())));
  mxSetField(s, 0, "device", string_array(rs.renderer.device_name()));
  mxSetField(s, 0, "uploadCount", double_scalar(static_cast<double>(r.upload_count)));
  mxSetField(s, 0, "uploadBytes", double_scalar(static_cast<double>(r.upload_bytes)));
  mxSetField(s, 0, "residentBytes", double_scalar(static_cast<double>(r.resident_bytes)));
  mxSetField(s, 0, "bufferBytes", double_scalar(static_cast<double>(r.buffer_bytes)));
  mxSetField(s, 0, "deviceFreeBytes", double_scalar(static_cast<double>(r.device_free_bytes)));
  mxSetField(s, 0, "deviceTotalBytes", double_scalar(static_cast<double>(r.device_total_bytes)));
  mxSetField(s, 0, "volumeUpdates", double_scalar(static_cast<double>(rs.volume_updates)));
  mxSetField(s, 0, "frames", double_scalar(static_cast<double>(rs.frames)));
  mxSetField(s, 0, "borrows", double_scalar(static_cast<double>(state().borrows)));
  mxSetField(s, 0, "marks", double_scalar(static_cast<double>(state().marks)));
  mxSetField(s, 0, "cachedVolumes", double_scalar(static_cast<double>(state().volumes.size())));
  mxSetField(s, 0, "volumes", resident_volumes(r.volumes));
  c.plhs[0] = s;
}

volren::Vec3 vec3(const std::vector<double>& v, std::size_t offset = 0) {
  return {static_cast<float>(v[offset]), static_cast<float>(v[offset + 1]),
          static_cast<float>(v[offset + 2])};
}

// Rows of an n x 3 matrix given as a 1x3 (same for every frame) or frames x 3 array.
std::vector<volren::Vec3> per_frame_rows(const mxArray* a, const std::string& name,
                                         std::size_t frames) {
  const std::vector<double> v = doubles(a, name);
  for (double x : v) {
    if (!std::isfinite(x)) invalid(name, "must be finite");
  }
  const std::size_t rows = mxGetM(a);
  if (mxGetN(a) != 3 || (rows != 1 && rows != frames)) {
    invalid(name, "must be 1x3 or " + std::to_string(frames) + "x3, got " +
                      std::to_string(mxGetM(a)) + "x" + std::to_string(mxGetN(a)));
  }
  std::vector<volren::Vec3> out(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    const std::size_t r = rows == 1 ? 0 : f;
    out[f] = {static_cast<float>(v[r]), static_cast<float>(v[r + rows]),
              static_cast<float>(v[r + 2 * rows])};
  }
  return out;
}

// Index (1-based, 0 = none) of a role's volume in the call's volume list.
std::size_t role_index(const mxArray* cfg, const char* name, std::size_t count) {
  const double v = scalar(field(cfg, name, "cfg"), std::string("cfg.") + name);
  if (v < 0 || v > static_cast<double>(count) || v != std::floor(v)) {
    invalid(std::string("cfg.") + name, "must be 0 or a volume index in [1, " +
                                            std::to_string(count) + "], got " + std::to_string(v));
  }
  return static_cast<std::size_t>(v);
}

// volren_mex('render', handle, cfg, ids, versions, data1, ..., dataK)
//   -> rgb (H x W x 3 [x n] single) [, alpha (H x W [x n] single)]
// cfg (built by VolumeRender.m; world conventions already applied there):
//   width, height, focalLength, distance, xOffset, stereo ('anaglyph' | 'sideBySide'),
//   rotations (3x3xn), factors, maskFactors (1x3 or nx3), color, opacityThreshold,
//   elementSize (x y z), lights (N x 6: x y z r g b), emission, absorption, reflection,
//   gradientX, gradientY, gradientZ, illumination, mask (volume indices, 0 = none),
//   maskThreshold, allowNonFinite, step (0 = the SPEC §4 default).
void cmd_render(const Call& c) {
  c.outputs(2);
  RendererState& rs = renderer_for(c.at(0, "handle"));
  const mxArray* cfg = c.at(1, "cfg");
  const mxArray* ids_arg = c.at(2, "ids");
  if (mxGetClassID(ids_arg) != mxUINT64_CLASS) invalid("ids", "must be uint64");
  const std::size_t count = mxGetNumberOfElements(ids_arg);
  const std::vector<double> versions = doubles(c.at(3, "versions"), "versions");
  if (versions.size() != count) invalid("versions", "must have one element per id");
  if (c.nrhs != 4 + static_cast<int>(count)) {
    invalid("volumes", "expected " + std::to_string(count) +
                           " data arrays after the versions, got " + std::to_string(c.nrhs - 4));
  }
  const auto* ids = static_cast<const std::uint64_t*>(mxGetData(ids_arg));
  std::vector<volren::Volume> vols;
  vols.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    vols.push_back(
        resolve_volume(ids[i], versions[i], c.prhs[4 + i], "volume " + std::to_string(i + 1)));
  }

  const int width = positive_int(field(cfg, "width", "cfg"), "ImageResolution(1)");
  const int height = positive_int(field(cfg, "height", "cfg"), "ImageResolution(2)");

  const mxArray* rot = field(cfg, "rotations", "cfg");
  const std::vector<double> rotations = doubles(rot, "RotationMatrix");
  const mwSize* rd = mxGetDimensions(rot);
  if (rotations.empty() || mxGetNumberOfDimensions(rot) > 3 || rd[0] != 3 || rd[1] != 3) {
    invalid("RotationMatrix", "must be 3x3 (3x3xn for a sequence)");
  }
  const std::size_t frames = rotations.size() / 9;

  volren::Pass pass;
  const auto role = [&](const char* name) -> std::optional<volren::Volume> {
    const std::size_t i = role_index(cfg, name, count);
    if (i == 0) return std::nullopt;
    return vols[i - 1];
  };
  pass.emission = role("emission");
  pass.absorption = role("absorption");
  if (auto r = role("reflection")) pass.reflection = *r;
  pass.gradient_x = role("gradientX");
  pass.gradient_y = role("gradientY");
  pass.gradient_z = role("gradientZ");
  pass.illumination = role("illumination");
  const std::optional<volren::Volume> mask_volume = role("mask");

  pass.color = vec3(finite_values(field(cfg, "color", "cfg"), "Color", 3));
  pass.opacity_threshold =
      static_cast<float>(scalar(field(cfg, "opacityThreshold", "cfg"), "OpacityThreshold"));
  pass.element_size = vec3(finite_values(field(cfg, "elementSize", "cfg"), "ElementSizeUm", 3));
  const double step = scalar(field(cfg, "step", "cfg"), "step");
  if (step != 0) pass.step = static_cast<float>(step);
  pass.allow_nonfinite = scalar(field(cfg, "allowNonFinite", "cfg"), "AllowNonFinite") != 0;

  const mxArray* lights_arg = field(cfg, "lights", "cfg");
  const std::vector<double> lights = doubles(lights_arg, "LightSources");
  if (!lights.empty()) {
    if (mxGetN(lights_arg) != 6) invalid("LightSources", "internal layout must be N x 6");
    const std::size_t n = mxGetM(lights_arg);
    for (std::size_t l = 0; l < n; ++l) {
      volren::Light light;
      light.position = {static_cast<float>(lights[l]), static_cast<float>(lights[l + n]),
                        static_cast<float>(lights[l + 2 * n])};
      light.color = {static_cast<float>(lights[l + 3 * n]), static_cast<float>(lights[l + 4 * n]),
                     static_cast<float>(lights[l + 5 * n])};
      pass.lights.push_back(light);
    }
  }

  const std::vector<volren::Vec3> factors =
      per_frame_rows(field(cfg, "factors", "cfg"), "factors", frames);
  const std::vector<volren::Vec3> mask_factors =
      per_frame_rows(field(cfg, "maskFactors", "cfg"), "maskFactors", frames);
  if (mask_volume) {
    const float t = static_cast<float>(scalar(field(cfg, "maskThreshold", "cfg"), "MaskThreshold"));
    pass.masks.push_back({volren::Mask::threshold(*mask_volume, t), {}});
  }

  volren::Camera camera;
  camera.focal_length = static_cast<float>(scalar(field(cfg, "focalLength", "cfg"), "FocalLength"));
  camera.distance = static_cast<float>(scalar(field(cfg, "distance", "cfg"), "DistanceToObject"));
  const double x_offset = scalar(field(cfg, "xOffset", "cfg"), "CameraXOffset");
  const std::string stereo = text(field(cfg, "stereo", "cfg"), "StereoOutput");
  volren::StereoOptions stereo_options;
  stereo_options.x_offset = static_cast<float>(x_offset);
  if (stereo == "anaglyph") {
    stereo_options.mode = volren::StereoMode::anaglyph;
  } else if (stereo == "sideBySide") {
    stereo_options.mode = volren::StereoMode::side_by_side;
  } else {
    invalid("StereoOutput", "must be anaglyph or sideBySide, got " + stereo);
  }

  // The whole output is allocated after the first frame: refuse an absurd sequence up front.
  volren::check_host_allocation(static_cast<std::size_t>(width) * height * (x_offset != 0 ? 2 : 1),
                                frames * 4 * sizeof(float), "frames");
  mxArray* rgb = nullptr;
  mxArray* alpha = nullptr;
  volren::Image image;
  for (std::size_t f = 0; f < frames; ++f) {
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) {
        // MATLAB's column-major 3x3: element (r, col) at r + 3*col.
        camera.rotation.m[r][col] = static_cast<float>(rotations[f * 9 + r + 3 * col]);
      }
    }
    pass.factors = {factors[f].x, factors[f].y, factors[f].z};
    if (mask_volume)
      pass.masks.front().factors = {mask_factors[f].x, mask_factors[f].y, mask_factors[f].z};
    const std::span<const volren::Pass> passes(&pass, 1);
    if (x_offset == 0) {
      rs.renderer.render_into(passes, camera, width, height, image);
    } else {
      image = volren::render_stereo(rs.renderer, passes, camera, width, height, stereo_options);
    }
    if (f == 0) {
      // Counted once the scene rendered: a failed render changes no bookkeeping.
      for (std::size_t i = 0; i < count; ++i) {
        auto [it, inserted] = rs.rendered_versions.emplace(ids[i], versions[i]);
        if (inserted || it->second != versions[i]) {
          it->second = versions[i];
          ++rs.volume_updates;
        }
      }
      const mwSize rgb_dims[4] = {static_cast<mwSize>(image.height),
                                  static_cast<mwSize>(image.width), 3, mw(frames)};
      rgb = numeric_array(std::span<const mwSize>(rgb_dims, frames > 1 ? 4 : 3), mxSINGLE_CLASS);
      if (c.nlhs >= 2) {
        const mwSize a_dims[3] = {static_cast<mwSize>(image.height),
                                  static_cast<mwSize>(image.width), mw(frames)};
        alpha = numeric_array(std::span<const mwSize>(a_dims, frames > 1 ? 3 : 2), mxSINGLE_CLASS);
      }
    }
    ++rs.frames;
    const std::size_t h = static_cast<std::size_t>(image.height);
    const std::size_t w = static_cast<std::size_t>(image.width);
    float* out = static_cast<float*>(mxGetData(rgb)) + f * h * w * 3;
    float* out_alpha = alpha ? static_cast<float*>(mxGetData(alpha)) + f * h * w : nullptr;
    // image(row, col, :) is pixel (col-1, row-1): row-major RGBA to column-major H x W x 3.
    for (std::size_t x = 0; x < w; ++x) {
      for (std::size_t y = 0; y < h; ++y) {
        const float* p = image.pixel(static_cast<int>(x), static_cast<int>(y));
        const std::size_t o = y + h * x;
        out[o] = p[0];
        out[o + h * w] = p[1];
        out[o + 2 * h * w] = p[2];
        if (out_alpha) out_alpha[o] = p[3];
      }
    }
  }
  c.plhs[0] = rgb;
  if (c.nlhs >= 2) c.plhs[1] = alpha;
}

// volren_mex('renderScene', file.json [, backend]) -> H x W x 4 single (RGBA): the scene file's
// first image (its stereo setting included; no animation), as the C++ API renders it.
void cmd_render_scene(const Call& c) {
  c.inputs(2);
  c.outputs(1);
  const volren::Scene scene = volren::load_scene(text(c.at(0, "scene file"), "scene file"));
  volren::RendererOptions options;
  options.backend =
      c.nrhs >= 2 ? volren::parse_backend(text(c.at(1, "backend"), "backend")) : scene.backend;
  volren::Renderer renderer(options);
  renderer.set_warning_handler([](const volren::Warning& w) { state().warnings.push_back(w); });
  const volren::Image image =
      scene.stereo ? volren::render_stereo(renderer, scene.passes, scene.camera, scene.width,
                                           scene.height, *scene.stereo)
                   : renderer.render(scene.passes, scene.camera, scene.width, scene.height);
  const std::size_t h = image.height, w = image.width;
  const mwSize dims[3] = {mw(h), mw(w), 4};
  mxArray* out = numeric_array(dims, mxSINGLE_CLASS);
  float* o = static_cast<float*>(mxGetData(out));
  for (std::size_t x = 0; x < w; ++x) {
    for (std::size_t y = 0; y < h; ++y) {
      const float* p = image.pixel(static_cast<int>(x), static_cast<int>(y));
      for (std::size_t ch = 0; ch < 4; ++ch) o[y + h * x + h * w * ch] = p[ch];
    }
  }
  c.plhs[0] = out;
}

// volren_mex('resize', data, [nx ny nz]) -> the array resampled to nx x ny x nz, of data's class
// (volren::resize: cell-centred linear, clamp to edge; integers rounded).
void cmd_resize(const Call& c) {
  c.inputs(2);
  c.outputs(1);
  const volren::Volume v = borrow_array(c.at(0, "data"), "Data");
  const std::vector<double> size = finite_values(c.at(1, "newsize"), "newsize", 3);
  volren::Dims m;
  std::size_t* md[3] = {&m.x, &m.y, &m.z};
  for (int i = 0; i < 3; ++i) {
    if (size[i] < 1 || size[i] != std::floor(size[i]) || size[i] > 1e9) {
      invalid("newsize", "must be positive integers, got " + std::to_string(size[i]));
    }
    *md[i] = static_cast<std::size_t>(size[i]);
  }
  c.plhs[0] = array_from_volume(volren::resize(v, m));
}

// volren_mex('grad', data) -> [gx, gy, gz] single: the derivatives along x, y and z (dims 1, 2,
// 3) of volren::gradient -- what MATLAB's gradient(F) computes for unit spacing (its outputs
// 2, 1, 3, because gradient's first output runs along columns).
void cmd_grad(const Call& c) {
  c.inputs(1);
  c.outputs(3);
  const volren::GradientVolumes g = volren::gradient(borrow_array(c.at(0, "data"), "Data"));
  c.plhs[0] = array_from_volume(g.x);
  if (c.nlhs >= 2) c.plhs[1] = array_from_volume(g.y);
  if (c.nlhs >= 3) c.plhs[2] = array_from_volume(g.z);
}

// volren_mex('hg', n, g [, 'original' | 'physical']) -> n x n x n single (SPEC §7 layout:
// linear index c*n^2 + a*n + b is MATLAB's (b+1, a+1, c+1)).
void cmd_hg(const Call& c) {
  c.inputs(3);
  c.outputs(1);
  const double nd = scalar(c.at(0, "n"), "n");
  if (nd != std::floor(nd) || nd < -2147483647.0 || nd > 2147483647.0) {
    invalid("n", "must be an integer, got " + std::to_string(nd));
  }
  const double g = scalar(c.at(1, "g"), "g");
  const std::string convention =
      c.nrhs >= 3 ? text(c.at(2, "convention"), "convention") : std::string("original");
  if (convention != "original" && convention != "physical") {
    invalid("convention", "must be 'original' or 'physical', got '" + convention + "'");
  }
  const int n = static_cast<int>(nd);
  const float gf = static_cast<float>(g);
  c.plhs[0] =
      array_from_volume(convention == "original" ? volren::henyey_greenstein(n, gf)
                                                 : volren::henyey_greenstein_physical(n, gf));
}

void cmd_h5read(const Call& c) {
  c.inputs(2);
  c.outputs(1);
  volren::LoadedVolume lv = volren::read_hdf5(text(c.at(0, "filename"), "filename"),
                                              text(c.at(1, "datasetname"), "datasetname"));
  for (const std::string& w : lv.warnings) state().warnings.push_back({"hdf5_conversion", w});
  c.plhs[0] = array_from_volume(lv.volume);
}

void cmd_h5readatt(const Call& c) {
  c.inputs(3);
  c.outputs(1);
  const std::vector<double> v = volren::read_hdf5_attribute(text(c.at(0, "filename"), "filename"),
                                                            text(c.at(1, "location"), "location"),
                                                            text(c.at(2, "attname"), "attname"));
  mxArray* out = mxCreateDoubleMatrix(v.size(), 1, mxREAL);
  if (!v.empty()) std::memcpy(mxGetPr(out), v.data(), v.size() * sizeof(double));
  c.plhs[0] = out;
}

void cmd_h5list(const Call& c) {
  c.inputs(1);
  c.outputs(1);
  c.plhs[0] =
      cell_of_strings(volren::list_hdf5_datasets(text(c.at(0, "filename"), "filename")), true);
}

// volren_mex('h5write', filename, dataset, data [, elementSizeXYZ])
void cmd_h5write(const Call& c) {
  c.inputs(4);
  c.outputs(0);
  const std::string file = text(c.at(0, "filename"), "filename");
  const std::string dataset = text(c.at(1, "dataset"), "dataset");
  const volren::Volume v = borrow_array(c.at(2, "data"), "data");
  if (c.nrhs >= 4) {
    const volren::Vec3 s = vec3(finite_values(c.at(3, "elementSize"), "elementSize", 3));
    volren::write_hdf5(file, dataset, v, &s);
  } else {
    volren::write_hdf5(file, dataset, v);
  }
}

// volren_mex('phantom', [nx ny nz], seed) -> [anatomy, expression, elementSizeXYZ]
void cmd_phantom(const Call& c) {
  c.inputs(2);
  c.outputs(3);
  const std::vector<double> d = finite_values(c.at(0, "size"), "size", 3);
  volren::PhantomOptions options;
  std::size_t* dims[3] = {&options.dims.x, &options.dims.y, &options.dims.z};
  for (int i = 0; i < 3; ++i) {
    if (d[i] < 1 || d[i] != std::floor(d[i]) || d[i] > 1e6) {
      invalid("size", "must be positive integers, got " + std::to_string(d[i]));
    }
    *dims[i] = static_cast<std::size_t>(d[i]);
  }
  if (c.nrhs >= 2) {
    const double seed = scalar(c.at(1, "seed"), "seed");
    if (seed < 0 || seed > 4294967295.0 || seed != std::floor(seed)) {
      invalid("seed", "must be an integer in [0, 2^32)");
    }
    options.seed = static_cast<std::uint32_t>(seed);
  }
  const volren::Phantom p = volren::make_phantom(options);
  c.plhs[0] = array_from_volume(p.anatomy);
  if (c.nlhs >= 2) c.plhs[1] = array_from_volume(p.expression);
  if (c.nlhs >= 3) {
    mxArray* s = mxCreateDoubleMatrix(1, 3, mxREAL);
    mxGetPr(s)[0] = p.element_size_um.x;
    mxGetPr(s)[1] = p.element_size_um.y;
    mxGetPr(s)[2] = p.element_size_um.z;
    c.plhs[2] = s;
  }
}

// volren_mex('movieOpen', filename, width, height, fps [, crf]) -> handle
// (.mp4: H.264 with constant rate factor crf, 0..51; a name with %d: numbered PNGs).
void cmd_movie_open(const Call& c) {
  c.inputs(5);
  c.outputs(1);
  const std::string file = text(c.at(0, "filename"), "filename");
  const int w = positive_int(c.at(1, "width"), "width");
  const int h = positive_int(c.at(2, "height"), "height");
  volren::MovieOptions options;
  options.fps = scalar(c.at(3, "fps"), "FrameRate");
  if (c.nrhs >= 5) {
    const double crf = scalar(c.at(4, "crf"), "crf");
    if (crf < 0 || crf > 51 || crf != std::floor(crf)) {
      invalid("crf", "must be an integer in [0, 51], got " + std::to_string(crf));
    }
    options.crf = static_cast<int>(crf);
  }
  auto writer = std::make_unique<volren::MovieWriter>(file, w, h, options);
  const std::uint64_t handle = fresh_id();
  state().movies.emplace(handle, std::move(writer));
  c.plhs[0] = uint64_value(handle);
}

// volren_mex('movieAdd', handle, frames): H x W x 3 [x n] single/double in [0, 1] or uint8.
void cmd_movie_add(const Call& c) {
  c.inputs(2);
  c.outputs(1);
  volren::MovieWriter& writer = movie_for(c.at(0, "handle"));
  const mxArray* frames = c.at(1, "frames");
  if (!is_real_array(frames)) invalid("frames", "must be a real numeric array");
  const mwSize nd = mxGetNumberOfDimensions(frames);
  const mwSize* d = mxGetDimensions(frames);
  if (nd > 4 || (nd >= 3 && d[2] != 3 && d[2] != 1)) {
    invalid("frames", "must be H x W, H x W x 3 or H x W x 3 x F");
  }
  const std::size_t h = d[0], w = d[1];
  const std::size_t ch = nd >= 3 ? d[2] : 1;
  const std::size_t count = nd >= 4 ? d[3] : 1;
  const mxClassID cls = mxGetClassID(frames);
  std::vector<double> v;
  double scale = 1.0;
  if (cls == mxUINT8_CLASS) {
    scale = 1.0 / 255.0;
  } else if (cls == mxUINT16_CLASS) {
    scale = 1.0 / 65535.0;
  } else if (cls != mxSINGLE_CLASS && cls != mxDOUBLE_CLASS && cls != mxLOGICAL_CLASS) {
    invalid("frames", "must be single, double, logical, uint8 or uint16, got " + class_of(frames));
  }
  v = doubles(frames, "frames");
  for (std::size_t f = 0; f < count; ++f) {
    volren::Image img(static_cast<int>(w), static_cast<int>(h));
    const double* base = v.data() + f * h * w * ch;
    for (std::size_t x = 0; x < w; ++x) {
      for (std::size_t y = 0; y < h; ++y) {
        float* p = img.pixel(static_cast<int>(x), static_cast<int>(y));
        for (std::size_t k = 0; k < 3; ++k) {
          const std::size_t kk = ch == 1 ? 0 : k;
          const double value = base[y + h * x + h * w * kk] * scale;
          p[k] = std::isfinite(value) ? static_cast<float>(value) : 0.0f;
        }
        p[3] = 1.0f;
      }
    }
    writer.add_frame(img);
  }
  if (c.nlhs >= 1) c.plhs[0] = double_scalar(writer.frames_written());
}

void cmd_movie_close(const Call& c) {
  c.inputs(1);
  c.outputs(1);
  const std::uint64_t h = uint64_scalar(c.at(0, "handle"), "handle");
  auto it = state().movies.find(h);
  if (it == state().movies.end()) invalid("handle", "is not an open movie writer");
  // Erased whether close() succeeds or throws: a failed writer is not retried.
  std::unique_ptr<volren::MovieWriter> writer = std::move(it->second);
  state().movies.erase(it);
  const int frames = writer->frames_written();
  writer->close();
  if (c.nlhs >= 1) c.plhs[0] = double_scalar(frames);
}

void cmd_movie_discard(const Call& c) {
  c.inputs(1);
  c.outputs(0);
  state().movies.erase(uint64_scalar(c.at(0, "handle"), "handle"));
}

// volren_mex('rotation', angles) -> 3x3: the rotation the C++ API (and a scene file's
// camera.rotate list) makes of k x 3 angles [a b c] in degrees, each applied as
// Camera::rotate(a, b, c) -- in float, as scenes compute it (tests compare against scenes).
void cmd_rotation(const Call& c) {
  c.inputs(1);
  c.outputs(1);
  const mxArray* a = c.at(0, "angles");
  const std::vector<double> v = doubles(a, "angles");
  if (!v.empty() && mxGetN(a) != 3) invalid("angles", "must be k x 3");
  const std::size_t k = v.size() / 3;
  volren::Camera camera;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      if (!std::isfinite(v[i + j * k])) invalid("angles", "must be finite");
    }
    camera.rotate(v[i], v[i + k], v[i + 2 * k]);
  }
  mxArray* out = mxCreateDoubleMatrix(3, 3, mxREAL);
  double* o = mxGetPr(out);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) o[r + 3 * col] = camera.rotation.m[r][col];
  }
  c.plhs[0] = out;
}

// volren_mex('backends') -> struct: cuda (a usable CUDA device exists), mp4 (MP4 output built)
void cmd_backends(const Call& c) {
  c.inputs(0);
  c.outputs(1);
  const char* names[] = {"cuda", "mp4"};
  mxArray* s = mxCreateStructMatrix(1, 1, 2, names);
  mxSetField(s, 0, "cuda", mxCreateLogicalScalar(volren::cuda_available()));
  mxSetField(s, 0, "mp4", mxCreateLogicalScalar(volren::MovieWriter::mp4_supported()));
  c.plhs[0] = s;
}

// volren_mex('state') -> struct with the MEX-wide counters (for tests).
void cmd_state(const Call& c) {
  c.inputs(0);
  c.outputs(1);
  const char* names[] = {"borrows",   "marks",  "cachedVolumes",
                         "renderers", "movies", "hostBytesInUse"};
  mxArray* s = mxCreateStructMatrix(1, 1, 6, names);
  mxSetField(s, 0, "borrows", double_scalar(static_cast<double>(state().borrows)));
  mxSetField(s, 0, "marks", double_scalar(static_cast<double>(state().marks)));
  mxSetField(s, 0, "cachedVolumes", double_scalar(static_cast<double>(state().volumes.size())));
  mxSetField(s, 0, "renderers", double_scalar(static_cast<double>(state().renderers.size())));
  mxSetField(s, 0, "movies", double_scalar(static_cast<double>(state().movies.size())));
  // Bytes of the volumes volren owns (borrowed views are not counted): shows that the
  // toolbox's volumes are not copied.
  mxSetField(s, 0, "hostBytesInUse",
             double_scalar(static_cast<double>(volren::host_bytes_in_use())));
  c.plhs[0] = s;
}

void dispatch(const Call& c) {
  using Handler = void (*)(const Call&);
  static const std::map<std::string, Handler> commands = {
      {"newId", cmd_new_id},
      {"forget", cmd_forget},
      {"new", cmd_new},
      {"delete", cmd_delete},
      {"render", cmd_render},
      {"renderScene", cmd_render_scene},
      {"memInfo", cmd_mem_info},
      {"memClear", cmd_mem_clear},
      {"resize", cmd_resize},
      {"grad", cmd_grad},
      {"hg", cmd_hg},
      {"h5read", cmd_h5read},
      {"h5readatt", cmd_h5readatt},
      {"h5list", cmd_h5list},
      {"h5write", cmd_h5write},
      {"phantom", cmd_phantom},
      {"movieOpen", cmd_movie_open},
      {"movieAdd", cmd_movie_add},
      {"movieClose", cmd_movie_close},
      {"movieDiscard", cmd_movie_discard},
      {"rotation", cmd_rotation},
      {"backends", cmd_backends},
      {"state", cmd_state},
  };
  auto it = commands.find(c.command);
  if (it == commands.end()) {
    std::string names;
    for (const auto& [name, handler] : commands) names += (names.empty() ? "" : ", ") + name;
    invalid("command", "unknown command '" + c.command + "'; known: " + names);
  }
  it->second(c);
}

void at_exit() { clear_state(); }

}  // namespace

void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  std::string error_id;
  std::string error_message;
  try {
    static const bool registered = [] {
      mexAtExit(at_exit);
      return true;
    }();
    (void)registered;
    if (nrhs < 1) invalid("command", "missing: call volren_mex(COMMAND, ...)");
    Call call{text(prhs[0], "command"), nlhs, plhs, nrhs - 1, prhs + 1};
    dispatch(call);
  } catch (const Error& e) {
    error_id = error_identifier(e.category());
    error_message = e.what();
  } catch (const std::bad_alloc&) {
    error_id = "volren:outOfHostMemory";
    error_message = "out of host memory";
  } catch (const std::exception& e) {
    error_id = "volren:internal";
    error_message = e.what();
  } catch (...) {
    error_id = "volren:internal";
    error_message = "unknown failure";
  }
  // Outside the try block: Octave raises both as C++ exceptions of its own.
  std::vector<volren::Warning> warnings = std::exchange(state().warnings, {});
  for (const volren::Warning& w : warnings) {
    const std::string id = "volren:" + camel_case(w.code);
    mexWarnMsgIdAndTxt(id.c_str(), "%s", w.message.c_str());
  }
  if (!error_id.empty()) mexErrMsgIdAndTxt(error_id.c_str(), "%s", error_message.c_str());
}
