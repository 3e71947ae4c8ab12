// volren_mex's file commands: HDF5 reading and writing (h5read, h5readatt, h5list, h5write)
// and movie writers held by handle (movieOpen, movieAdd, movieClose, movieDiscard).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mex.h"
#include "mex_args.hpp"
#include "mex_commands.hpp"
#include "mex_state.hpp"
#include "volren/formats.hpp"
#include "volren/image.hpp"
#include "volren/limits.hpp"
#include "volren/math.hpp"
#include "volren/movie.hpp"
#include "volren/volume.hpp"

namespace volren::mex {
namespace {

volren::MovieWriter& movie_for(const mxArray* a) {
  const std::uint64_t h = uint64_scalar(a, "handle");
  auto it = state().movies.find(h);
  if (it == state().movies.end()) invalid("handle", "is not an open movie writer");
  return *it->second;
}

}  // namespace

void cmd_h5read(const Call& c) {
  c.inputs(2);
  c.outputs(1);
  volren::LoadedVolume lv = volren::read_hdf5(text(c.at(0, "filename"), "filename"),
                                              text(c.at(1, "datasetname"), "datasetname"));
  for (const std::string& w : lv.warnings) state().warnings.push_back({"hdf5_conversion", w});
  // The array is a copy: it and the volume exist together until this returns.
  volren::check_host_allocation(lv.volume.bytes(), "filename");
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

// volren_mex('h5write', filename, dataset, data [, elementSizeXYZ [, 'replace']])
// As MATLAB's h5write, an existing dataset receives the values when its size and class match
// (its attributes are kept); 'replace' replaces a dataset of another size or class. A missing
// dataset is created (MATLAB needs h5create first). A group is never overwritten. elementSize
// [] writes no element_size_um.
void cmd_h5write(const Call& c) {
  c.inputs(5);
  c.outputs(0);
  const std::string file = text(c.at(0, "filename"), "filename");
  const std::string dataset = text(c.at(1, "dataset"), "dataset");
  const volren::Volume v = borrow_array(c.at(2, "data"), "data");
  volren::Hdf5Existing existing = volren::Hdf5Existing::write_into;
  if (c.nrhs >= 5) {
    if (text(c.at(4, "mode"), "mode") != "replace") invalid("mode", "must be 'replace'");
    existing = volren::Hdf5Existing::replace;
  }
  if (c.nrhs >= 4 && !mxIsEmpty(c.at(3, "elementSize"))) {
    const volren::Vec3 s = vec3(finite_values(c.at(3, "elementSize"), "elementSize", 3));
    volren::write_hdf5(file, dataset, v, &s, existing);
  } else {
    volren::write_hdf5(file, dataset, v, nullptr, existing);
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

}  // namespace volren::mex
