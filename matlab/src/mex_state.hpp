// What volren_mex keeps between calls: borrowed views of MATLAB volumes, renderers and movie
// writers by handle, counters for the tests, and the warnings of the call under way. Defined in
// mex_main.cpp.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "mex.h"
#include "volren/movie.hpp"
#include "volren/renderer.hpp"
#include "volren/volume.hpp"

namespace volren::mex {

/// The borrowed view of one MATLAB Volume's Data, and what it was made from.
struct CachedVolume {
  double version;
  const void* data;
  mxClassID cls;
  Dims dims;
  Volume volume;
};

struct RendererState {
  explicit RendererState(RendererOptions options) : renderer(options) {}
  Renderer renderer;
  /// Version of each MATLAB Volume (by Id) as last rendered: a render that finds a volume
  /// new or at another version counts one volume update -- what a GPU backend uploads.
  std::unordered_map<std::uint64_t, double> rendered_versions;
  std::uint64_t volume_updates = 0;
  std::uint64_t frames = 0;
};

struct State {
  std::unordered_map<std::uint64_t, CachedVolume> volumes;
  std::map<std::uint64_t, std::unique_ptr<RendererState>> renderers;
  std::map<std::uint64_t, std::unique_ptr<MovieWriter>> movies;
  std::uint64_t next_id = 0;
  std::uint64_t borrows = 0;      ///< views made (first use, or a new Version in new memory)
  std::uint64_t marks = 0;        ///< views marked changed (a new Version in the same memory)
  std::vector<Warning> warnings;  ///< raised as MATLAB warnings when the call ends
};

State& state();

/// A new Id or handle, never one given out before (also across reloads of the MEX file).
std::uint64_t fresh_id();

/// The borrowed view of the MATLAB Volume `id` at `version` whose Data is `data` (called `name`
/// in errors): the cached one while (data pointer, dims, class) are unchanged.
Volume resolve_volume(std::uint64_t id, double version, const mxArray* data,
                      const std::string& name);

}  // namespace volren::mex
