// volren_mex: the one MEX entry point of the MATLAB / GNU Octave toolbox (matlab/*.m).
//
//   out = volren_mex(COMMAND, args...)
//
// dispatches on COMMAND (the table in dispatch() lists them all; mex_commands.hpp says which
// file defines each). It is a thin layer over the C++ API: renderers and movie writers live in
// tables here and MATLAB holds them by uint64 handles, which are looked up (never cast to
// pointers), so a stale or made-up handle is an error, not a crash.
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
#include <chrono>
#include <exception>
#include <map>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "mex.h"
#include "mex_args.hpp"
#include "mex_commands.hpp"
#include "mex_state.hpp"
#include "volren/error.hpp"
#include "volren/movie.hpp"
#include "volren/renderer.hpp"

namespace volren::mex {

State& state() {
  static State s;
  return s;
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

Volume resolve_volume(std::uint64_t id, double version, const mxArray* data,
                      const std::string& name) {
  if (!is_real_array(data)) {
    invalid(name, "must be a real, non-sparse numeric array, got " + class_of(data));
  }
  const Dims dims = volume_dims(data, name);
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
  Volume v = borrow_array(data, name);
  s.volumes.insert_or_assign(id,
                             CachedVolume{version, mxGetData(data), mxGetClassID(data), dims, v});
  ++s.borrows;
  return v;
}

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

// volren_mex('backends') -> struct: cuda (a usable CUDA device exists), mp4 (MP4 output built)
void cmd_backends(const Call& c) {
  c.inputs(0);
  c.outputs(1);
  const char* names[] = {"cuda", "mp4"};
  mxArray* s = mxCreateStructMatrix(1, 1, 2, names);
  mxSetField(s, 0, "cuda", mxCreateLogicalScalar(cuda_available()));
  mxSetField(s, 0, "mp4", mxCreateLogicalScalar(MovieWriter::mp4_supported()));
  c.plhs[0] = s;
}

namespace {

void clear_state() {
  State& s = state();
  s.movies.clear();  // a writer destroyed without close() removes its temporary file
  s.renderers.clear();
  s.volumes.clear();
}

void dispatch(const Call& c) {
  using Handler = void (*)(const Call&);
  static const std::map<std::string, Handler> commands = {
      {"newId", cmd_new_id},
      {"forget", cmd_forget},
      {"new", cmd_new},
      {"delete", cmd_delete},
      {"render", cmd_render},
      {"check", cmd_check},
      {"renderScene", cmd_render_scene},
      {"renderSceneFile", cmd_render_scene_file},
      {"normalize", cmd_normalize},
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
}  // namespace volren::mex

void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  using namespace volren::mex;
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
  } catch (const volren::Error& e) {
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
