// The bad-input battery: one table of SPEC §12 rules and reader errors, each fed
// through every front end that exists --
//   * the C++ API (the call that breaks the rule),
//   * scene files: load_scene + Renderer::render, the path the CLI takes,
//   * the CLI: exit code and the message on stderr (VOLREN_CLI_PATH),
//   * the MEX: not part of the tree yet (matlab/); its cases join this table when it lands,
// and each time a following valid render must still succeed -- with the renderer that has just
// refused a call giving the same bits as before, so its caches are consistent.
//
// A case leaves a front end empty where that front end cannot express it (JSON has no NaN;
// Dims cannot be negative in C++).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/scratch_dir.hpp"
#include "volren/formats.hpp"
#include "volren/io.hpp"
#include "volren/limits.hpp"
#include "volren/scene.hpp"
#include "volren/volren.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using volren::Camera;
using volren::Dims;
using volren::ErrorCategory;
using volren::Image;
using volren::Pass;
using volren::Renderer;
using volren::Volume;
using volren::test::ScratchDir;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kWidth = 9;
constexpr int kHeight = 7;
const Dims kDims{4, 4, 3};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::vector<float> blob() {
  std::vector<float> v(kDims.count());
  for (std::size_t k = 0; k < kDims.z; ++k)
    for (std::size_t j = 0; j < kDims.y; ++j)
      for (std::size_t i = 0; i < kDims.x; ++i) {
        const double x = (i + 0.5) / kDims.x - 0.5, y = (j + 0.5) / kDims.y - 0.5,
                     z = (k + 0.5) / kDims.z - 0.5;
        v[i + kDims.x * (j + kDims.y * k)] = static_cast<float>(std::exp(-6.0 * (x * x + y * y + z * z)));
      }
  return v;
}

std::string float_bytes(const std::vector<float>& v) {
  std::string b(v.size() * sizeof(float), '\0');
  std::memcpy(b.data(), v.data(), b.size());  // little-endian hosts, as the scene says
  return b;
}

Pass valid_pass() {
  Pass p;
  const Volume e = Volume::from_vector(kDims, blob());
  p.emission = e;
  p.absorption = e;
  p.illumination = volren::henyey_greenstein(4, 0.5f);
  p.lights = {volren::Light{{0.0f, 15.0f, -15.0f}, {1.0f, 1.0f, 1.0f}}};
  p.factors.absorption = 3.0f;
  return p;
}

// The scene-file twin of valid_pass(): v.raw holds blob().
json valid_scene() {
  return json::parse(R"({
    "image": {"width": 9, "height": 7},
    "backend": "cpu",
    "camera": {"focal_length": 3.0, "distance": 6.0, "rotate": [[20, 30, 0]]},
    "lights": [{"position": [0, 15, -15], "color": [1, 1, 1]}],
    "volumes": {
      "v": {"raw": "v.raw", "dims": [4, 4, 3], "type": "float32"},
      "hg": {"henyey_greenstein": {"size": 4, "g": 0.5}}
    },
    "passes": [{"emission": "v", "absorption": "v", "illumination": "hg",
                "factors": {"absorption": 3.0}}]
  })");
}

Camera valid_camera() {
  Camera c;
  c.rotate(20, 30, 0);
  return c;
}

// Small valid files of each format, and broken variants, written into `dir`.
struct Files {
  std::map<std::string, std::string> bytes;  // name -> contents
};

std::string nifti_bytes(bool truncated) {
  // NIfTI-1 single file: 348-byte header, 4 extension bytes, then uint8 4x4x3 samples.
  std::string h(352, '\0');
  auto put_i32 = [&](std::size_t at, std::int32_t v) { std::memcpy(&h[at], &v, 4); };
  auto put_i16 = [&](std::size_t at, std::int16_t v) { std::memcpy(&h[at], &v, 2); };
  auto put_f32 = [&](std::size_t at, float v) { std::memcpy(&h[at], &v, 4); };
  put_i32(0, 348);                         // sizeof_hdr
  const std::int16_t dim[8] = {3, 4, 4, 3, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put_i16(40 + 2 * i, dim[i]);
  put_i16(70, 2);                          // datatype: DT_UINT8
  put_i16(72, 8);                          // bitpix
  for (int i = 0; i < 4; ++i) put_f32(76 + 4 * i, 1.0f);  // pixdim
  put_f32(108, 352.0f);                    // vox_offset
  std::memcpy(&h[344], "n+1\0", 4);        // magic
  std::string data(kDims.count(), '\x40');
  if (truncated) data.resize(5);
  return h + data;
}

// One row of the battery.
struct Case {
  std::string name{};
  ErrorCategory category = ErrorCategory::invalid_argument;
  // C++ API: performs the bad call with the fixture's renderer (empty: not expressible).
  std::function<void(Renderer&)> api{};
  std::string api_argument{};  // expected to be part of Error::argument()
  std::string api_what{};      // expected to be part of what()
  // Scene file: changes the valid scene and may add files (empty: not expressible).
  std::function<void(json&, Files&)> scene{};
  std::string scene_what{};  // expected to be part of what() and of the CLI's stderr
  std::string cli_args{};    // extra CLI arguments
  int cli_exit = 2;
  bool cli_only = false;  // the rule lives in the CLI's own option parsing
  // When the scene-file form fails in another category than the API form.
  std::optional<ErrorCategory> scene_category{};
  // MEX (Octave toolbox): statements that break the rule on a valid VolumeRender `r` whose
  // data is `d` (4x4x3 single); r.render() follows. Expected identifier: volren:<category>.
  std::string mex{};
};

std::vector<Case> battery() {
  std::vector<Case> c;
  auto render_with = [](std::function<void(Pass&, Camera&, int&, int&)> change) {
    return [change](Renderer& r) {
      Pass p = valid_pass();
      Camera cam = valid_camera();
      int w = kWidth, h = kHeight;
      change(p, cam, w, h);
      (void)r.render(p, cam, w, h);
    };
  };

  // --- volumes: dims, data size -------------------------------------------------------------
  c.push_back({.name = "zero_dims",
               .api = [](Renderer&) { (void)Volume::zeros({0, 4, 4}, volren::SampleType::float32); },
               .api_argument = "dims",
               .api_what = ">= 1",
               .scene = [](json& s, Files&) { s["volumes"]["v"]["dims"] = {0, 4, 3}; },
               .scene_what = "volumes.v.dims[0]"});
  c.push_back({.name = "negative_dims",
               .scene = [](json& s, Files&) { s["volumes"]["v"]["dims"] = {4, -4, 3}; },
               .scene_what = "volumes.v.dims[1]"});
  c.push_back({.name = "dims_product_overflows",
               .api = [](Renderer&) {
                 (void)Volume::zeros({std::size_t{1} << 40, std::size_t{1} << 40, 1},
                                     volren::SampleType::uint8);
               },
               .api_argument = "dims",
               .api_what = "overflows",
               .scene = [](json& s, Files&) {
                 s["volumes"]["v"]["dims"] = {2147483648LL, 2147483648LL, 2147483648LL};
               },
               .scene_what = "volumes.v.dims"});
  c.push_back({.name = "data_size_differs_from_dims",
               .api = [](Renderer&) { (void)Volume::from_vector(kDims, std::vector<float>(47)); },
               .api_argument = "data",
               .api_what = "expected nx*ny*nz = 48",
               .scene = [](json& s, Files&) { s["volumes"]["v"]["dims"] = {4, 4, 4}; },
               .scene_what = "need 256 bytes",
               .scene_category = ErrorCategory::io});  // the file is what does not fit
  // --- spacing, step -------------------------------------------------------------------------
  c.push_back({.name = "zero_spacing",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.element_size = {1, 0, 1}; }),
               .api_argument = "passes[0].element_size",
               .scene = [](json& s, Files&) { s["passes"][0]["element_size"] = {1, 0, 1}; },
               .scene_what = "passes[0].element_size[1]"});
  c.push_back({.name = "negative_spacing",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.element_size = {-1, 1, 1}; }),
               .api_argument = "passes[0].element_size",
               .scene = [](json& s, Files&) { s["passes"][0]["element_size"] = {-1, 1, 1}; },
               .scene_what = "passes[0].element_size[0]"});
  c.push_back({.name = "nonfinite_spacing",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.element_size = {1, 1, kInf}; }),
               .api_argument = "passes[0].element_size"});
  c.push_back({.name = "zero_step",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.step = 0.0f; }),
               .api_argument = "passes[0].step",
               .scene = [](json& s, Files&) { s["passes"][0]["step"] = 0; },
               .scene_what = "passes[0].step"});
  c.push_back({.name = "step_too_small_for_the_box",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.step = 1e-30f; }),
               .api_argument = "passes[0].step",
               .api_what = "samples along the box diagonal",
               .scene = [](json& s, Files&) { s["passes"][0]["step"] = 1e-7; },
               .scene_what = "passes[0].step"});
  c.push_back({.name = "spacing_ratio_beyond_float",
               .api = render_with([](Pass& p, Camera&, int&, int&) {
                 p.element_size = {1e-30f, 1e30f, 1.0f};
               }),
               .api_argument = "passes[0].element_size",
               .api_what = "[1e-30, 1e30]",
               .scene = [](json& s, Files&) { s["passes"][0]["element_size"] = {1e30, 1e-30, 1e-30}; },
               .scene_what = "passes[0].element_size"});
  // --- image size ----------------------------------------------------------------------------
  c.push_back({.name = "zero_width",
               .api = render_with([](Pass&, Camera&, int& w, int&) { w = 0; }),
               .api_argument = "width",
               .scene = [](json& s, Files&) { s["image"]["width"] = 0; },
               .scene_what = "image.width"});
  c.push_back({.name = "zero_height_option",
               .scene_what = "--height",
               .cli_args = "--height 0",
               .cli_only = true});
  c.push_back({.name = "height_above_device_limit",
               .api = render_with([](Pass&, Camera&, int&, int& h) { h = 1 << 20; }),
               .api_argument = "height",
               .api_what = "must be in [1, ",
               .scene = [](json& s, Files&) { s["image"]["height"] = 1 << 20; },
               .scene_what = "height: must be in [1, "});
  // --- camera --------------------------------------------------------------------------------
  c.push_back({.name = "nan_camera_distance",
               .api = render_with([](Pass&, Camera& cam, int&, int&) { cam.distance = kNaN; }),
               .api_argument = "camera.distance"});
  c.push_back({.name = "camera_distance_beyond_float",
               .scene = [](json& s, Files&) { s["camera"]["distance"] = 1e39; },
               .scene_what = "camera.distance"});
  c.push_back({.name = "inf_focal_length",
               .api = render_with([](Pass&, Camera& cam, int&, int&) { cam.focal_length = kInf; }),
               .api_argument = "camera.focal_length",
               .scene = [](json& s, Files&) { s["camera"]["focal_length"] = 0; },
               .scene_what = "camera.focal_length"});
  c.push_back({.name = "rotation_not_orthonormal",
               .api = render_with([](Pass&, Camera& cam, int&, int&) { cam.rotation.m[0][0] = 2; }),
               .api_argument = "camera.rotation",
               .scene =
                   [](json& s, Files&) {
                     s["camera"].erase("rotate");
                     s["camera"]["rotation"] = {{2, 0, 0}, {0, 1, 0}, {0, 0, 1}};
                   },
               .scene_what = "camera.rotation: must be orthonormal"});
  // --- illumination table --------------------------------------------------------------------
  c.push_back({.name = "g_outside_range",
               .api = [](Renderer&) { (void)volren::henyey_greenstein(4, 1.5f); },
               .api_argument = "g",
               .api_what = "(-1, 1)",
               .scene = [](json& s, Files&) { s["volumes"]["hg"]["henyey_greenstein"]["g"] = -1.5; },
               .scene_what = "volumes.hg.henyey_greenstein.g"});
  c.push_back({.name = "table_size_below_two",
               .api = [](Renderer&) { (void)volren::henyey_greenstein_physical(1, 0.5f); },
               .api_argument = "n",
               .api_what = ">= 2",
               .scene = [](json& s, Files&) { s["volumes"]["hg"]["henyey_greenstein"]["size"] = 1; },
               .scene_what = "volumes.hg.henyey_greenstein.size"});
  // --- pass ----------------------------------------------------------------------------------
  c.push_back({.name = "opacity_threshold_zero",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.opacity_threshold = 0; }),
               .api_argument = "passes[0].opacity_threshold",
               .api_what = "(0, 1]",
               .scene = [](json& s, Files&) { s["passes"][0]["opacity_threshold"] = 0; },
               .scene_what = "passes[0].opacity_threshold"});
  c.push_back({.name = "opacity_threshold_above_one",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.opacity_threshold = 1.01f; }),
               .api_argument = "passes[0].opacity_threshold",
               .scene = [](json& s, Files&) { s["passes"][0]["opacity_threshold"] = 1.01; },
               .scene_what = "passes[0].opacity_threshold"});
  c.push_back({.name = "missing_emission",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.emission.reset(); }),
               .api_argument = "passes[0].emission",
               .scene = [](json& s, Files&) { s["passes"][0].erase("emission"); },
               .scene_what = "passes[0].emission: required key is missing"});
  c.push_back({.name = "missing_absorption",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.absorption.reset(); }),
               .api_argument = "passes[0].absorption",
               .scene = [](json& s, Files&) { s["passes"][0].erase("absorption"); },
               .scene_what = "passes[0].absorption: required key is missing"});
  c.push_back({.name = "partial_gradient",
               .api = render_with([](Pass& p, Camera&, int&, int&) {
                 p.gradient_x = Volume::constant(1.0f);
                 p.gradient_z = Volume::constant(1.0f);
               }),
               .api_argument = "passes[0].gradient",
               .api_what = "got 2",
               .scene = [](json& s, Files&) { s["passes"][0]["gradient"] = {{"x", "v"}, {"z", "v"}}; },
               .scene_what = "passes[0].gradient.y"});
  c.push_back({.name = "nonfinite_factor_color_light",
               .api = render_with([](Pass& p, Camera&, int&, int&) { p.lights[0].position.y = kNaN; }),
               .api_argument = "passes[0].lights[0].position",
               .scene = [](json& s, Files&) { s["passes"][0]["factors"]["emission"] = -1e300; },
               .scene_what = "passes[0].factors.emission"});
  // --- voxels --------------------------------------------------------------------------------
  c.push_back({.name = "nan_inf_voxels",
               .api = render_with([](Pass& p, Camera&, int&, int&) {
                 std::vector<float> v = blob();
                 v[1] = kNaN;
                 v[17] = kInf;
                 v[30] = -kInf;
                 p.absorption = Volume::from_vector(kDims, std::move(v));
               }),
               .api_argument = "passes[0].absorption",
               .api_what = "has 3 NaN/Inf voxels",
               .scene = [](json& s, Files& f) {
                 std::vector<float> v = blob();
                 v[5] = kNaN;
                 v[6] = kNaN;
                 f.bytes["nan.raw"] = float_bytes(v);
                 s["volumes"]["v"]["raw"] = "nan.raw";
               },
               .scene_what = "has 2 NaN/Inf voxels"});
  // --- scene files themselves ----------------------------------------------------------------
  c.push_back({.name = "unknown_key",
               .scene = [](json& s, Files&) { s["passes"][0]["emision"] = "v"; },
               .scene_what = "passes[0].emision: unknown key"});
  c.push_back({.name = "unknown_volume_reference",
               .scene = [](json& s, Files&) { s["passes"][0]["reflection"] = "nope"; },
               .scene_what = "passes[0].reflection: unknown volume \"nope\""});
  // --- resource limits -----------------------------------------------------------------------
  c.push_back({.name = "host_memory_limit",
               .category = ErrorCategory::out_of_host_memory,
               .api = [](Renderer&) {
                 volren::set_max_host_bytes(1 << 20);
                 struct Restore {
                   ~Restore() { volren::set_max_host_bytes(0); }
                 } restore;
                 (void)Volume::zeros({512, 512, 2}, volren::SampleType::float32);
               },
               .api_argument = "dims",
               .api_what = "host memory limit",
               .scene = [](json& s, Files&) {
                 s["volumes"]["big"] = {{"phantom", {{"channel", "anatomy"}, {"size", {256, 256, 256}}}}};
               },
               .scene_what = "host memory limit",
               .cli_args = "--max-memory 1M",
               .cli_exit = 1});
  // --- readers: missing, garbage and truncated files -----------------------------------------
  c.push_back({.name = "raw_missing_file",
               .category = ErrorCategory::io,
               .api = [](Renderer&) { (void)volren::read_raw("no_such.raw", kDims, volren::SampleType::uint8); },
               .api_argument = "no_such.raw",
               .api_what = "no such file",
               .scene = [](json& s, Files&) { s["volumes"]["v"]["raw"] = "no_such.raw"; },
               .scene_what = "no_such.raw"});
  c.push_back({.name = "npy_garbage",
               .category = ErrorCategory::io,
               .api = [](Renderer&) {
                 ScratchDir d;
                 (void)volren::read_npy(d.write("x.npy", "not an npy file at all"));
               },
               .api_argument = "x.npy",
               .api_what = "magic"});

  struct Format {
    const char* kind;  // scene-file key
    const char* ext;
    bool available;
    std::function<volren::LoadedVolume(const fs::path&)> read;
    std::function<std::string(ScratchDir&)> valid_bytes;  // a small valid file
  };
  const Volume small = Volume::from_vector(kDims, blob());
  std::vector<Format> formats = {
      {"hdf5", ".h5", volren::have_hdf5(),
       [](const fs::path& p) { return volren::read_hdf5(p, "/v"); },
       [small](ScratchDir& d) {
         volren::write_hdf5(d / "tmp.h5", "/v", small);
         return ScratchDir::read(d / "tmp.h5");
       }},
      {"tiff", ".tif", volren::have_tiff(), [](const fs::path& p) { return volren::read_tiff_stack(p); },
       [small](ScratchDir& d) {
         volren::write_tiff_stack(d / "tmp.tif", small);
         return ScratchDir::read(d / "tmp.tif");
       }},
      {"nrrd", ".nrrd", volren::have_nrrd(), [](const fs::path& p) { return volren::read_nrrd(p); },
       [small](ScratchDir& d) {
         volren::write_nrrd(d / "tmp.nrrd", small);
         return ScratchDir::read(d / "tmp.nrrd");
       }},
      {"nifti", ".nii", volren::have_nifti(), [](const fs::path& p) { return volren::read_nifti(p); },
       [](ScratchDir&) { return nifti_bytes(false); }},
  };
  for (const Format& f : formats) {
    if (!f.available) continue;
    for (const char* defect : {"missing", "garbage", "truncated"}) {
      const std::string file = std::string(defect) + f.ext;
      const std::string what = defect;
      auto make = [f, what, file](ScratchDir& d) -> std::optional<fs::path> {
        if (what == "missing") return d / file;
        std::string bytes = what == "garbage" ? std::string(600, 'G') : f.valid_bytes(d);
        if (what == "truncated") {
          bytes = f.kind == std::string("nifti") ? nifti_bytes(true) : bytes.substr(0, bytes.size() * 2 / 3);
        }
        return d.write(file, bytes);
      };
      Case row;
      row.name = std::string(f.kind) + "_" + defect;
      row.category = ErrorCategory::io;
      row.api = [f, make](Renderer&) {
        ScratchDir d;
        (void)f.read(*make(d));
      };
      row.api_argument = file;
      row.scene = [f, file, what](json& s, Files& files) {
        json entry = {{f.kind, file}};
        if (std::string(f.kind) == "hdf5") entry["dataset"] = "/v";
        s["volumes"]["v"] = entry;
        if (what == "garbage") files.bytes[file] = std::string(600, 'G');
        if (what == "truncated") {
          ScratchDir d;
          const std::string bytes = f.valid_bytes(d);
          files.bytes[file] = std::string(f.kind) == "nifti" ? nifti_bytes(true)
                                                              : bytes.substr(0, bytes.size() * 2 / 3);
        }
      };
      row.scene_what = file;
      c.push_back(row);
    }
  }
  if (volren::have_hdf5()) {
    c.push_back({.name = "hdf5_missing_dataset",
                 .api = [small](Renderer&) {
                   ScratchDir d;
                   volren::write_hdf5(d / "f.h5", "/anatomy/v", small);
                   (void)volren::read_hdf5(d / "f.h5", "/anatomy/w");
                 },
                 .api_argument = "f.h5",
                 .api_what = "/anatomy/v",  // the error lists what the file holds
                 .scene = [small](json& s, Files& files) {
                   ScratchDir d;
                   volren::write_hdf5(d / "f.h5", "/anatomy/v", small);
                   files.bytes["f.h5"] = ScratchDir::read(d / "f.h5");
                   s["volumes"]["v"] = {{"hdf5", "f.h5"}, {"dataset", "/anatomy/w"}};
                 },
                 .scene_what = "/anatomy/v"});
  }
  // The MEX front end: the toolbox's own properties and constructors.
  const std::map<std::string, std::string> mex = {
      {"zero_dims", "r.VolumeEmission = Volume(single(zeros(0, 4, 3)));"},
      {"zero_spacing", "r.ElementSizeUm = [1 0 1];"},
      {"negative_spacing", "r.ElementSizeUm = [-1 1 1];"},
      {"spacing_ratio_beyond_float", "r.ElementSizeUm = [1e30 1e-30 1e-30];"},
      {"zero_width", "r.ImageResolution = [0 4];"},
      {"height_above_device_limit", "r.ImageResolution = [9 1048576];"},
      {"nan_camera_distance", "r.DistanceToObject = NaN;"},
      {"inf_focal_length", "r.FocalLength = Inf;"},
      {"rotation_not_orthonormal", "r.RotationMatrix = [2 0 0; 0 1 0; 0 0 1];"},
      {"g_outside_range", "r.VolumeIllumination = Volume(HenyeyGreenstein(4, 1.5));"},
      {"table_size_below_two", "r.VolumeIllumination = Volume(HenyeyGreenstein(1, 0.5));"},
      {"opacity_threshold_zero", "r.OpacityThreshold = 0;"},
      {"opacity_threshold_above_one", "r.OpacityThreshold = 1.01;"},
      {"missing_emission", "r.VolumeEmission = false;"},
      {"missing_absorption", "r.VolumeAbsorption = false;"},
      {"partial_gradient", "r.VolumeGradientX = Volume(d); r.VolumeGradientZ = Volume(d);"},
      {"nonfinite_factor_color_light", "r.LightSources = LightSource([0 NaN -15], [1 1 1]);"},
      {"nan_inf_voxels", "e = d; e(2) = NaN; e(18) = Inf; e(31) = -Inf; r.VolumeAbsorption = Volume(e);"},
  };
  for (Case& row : c) {
    if (const auto it = mex.find(row.name); it != mex.end()) row.mex = it->second;
  }
  return c;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all = battery();
  return all;
}

// Writes the valid scene's files, the case's scene and extra files; returns the scene path.
fs::path write_scene(const ScratchDir& dir, const Case& c) {
  dir.write("v.raw", float_bytes(blob()));
  json scene = valid_scene();
  Files files;
  if (c.scene) c.scene(scene, files);
  for (const auto& [name, bytes] : files.bytes) dir.write(name, bytes);
  return dir.write("scene.json", scene.dump(2));
}

class BadInput : public ::testing::TestWithParam<std::size_t> {
 protected:
  static volren::RendererOptions cpu() {
    volren::RendererOptions o;
    o.backend = volren::Backend::cpu;
    o.threads = 2;
    return o;
  }
  void SetUp() override {
    Renderer fresh(cpu());
    reference_ = fresh.render(valid_pass(), valid_camera(), kWidth, kHeight);
    double sum = 0;
    for (float v : reference_.rgba) sum += v;
    ASSERT_GT(sum, 0.0) << "the valid scene must produce light";
  }
  // The renderer that has just refused a call must still give the reference bits.
  void expect_usable() {
    const Image img = renderer_.render(valid_pass(), valid_camera(), kWidth, kHeight);
    ASSERT_EQ(img.rgba.size(), reference_.rgba.size());
    EXPECT_EQ(std::memcmp(img.rgba.data(), reference_.rgba.data(), img.rgba.size() * sizeof(float)), 0)
        << "a failed call changed what the renderer renders";
  }
  // Runs fn expecting volren::Error of the case's category; returns it.
  std::optional<volren::Error> expect_error(const Case& c, ErrorCategory category,
                                            const std::function<void()>& fn) {
    try {
      fn();
    } catch (const volren::Error& e) {
      EXPECT_EQ(volren::to_string(e.category()), std::string(volren::to_string(category)))
          << c.name << ": " << e.what();
      return e;
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.name << ": not a volren::Error: " << e.what();
      return std::nullopt;
    }
    ADD_FAILURE() << c.name << ": nothing was thrown";
    return std::nullopt;
  }

  Renderer renderer_{cpu()};
  Image reference_;
};

TEST_P(BadInput, CppApi) {
  const Case& c = cases()[GetParam()];
  if (!c.api) GTEST_SKIP() << c.name << " cannot be expressed through the C++ API";
  const auto e = expect_error(c, c.category, [&] { c.api(renderer_); });
  if (e) {
    EXPECT_TRUE(contains(e->argument(), c.api_argument))
        << c.name << ": argument \"" << e->argument() << "\", expected " << c.api_argument;
    EXPECT_TRUE(contains(e->what(), c.api_what)) << c.name << ": " << e->what();
  }
  expect_usable();
}

TEST_P(BadInput, SceneFile) {
  const Case& c = cases()[GetParam()];
  if (!c.scene || c.cli_only) GTEST_SKIP() << c.name << " cannot be expressed in a scene file";
  ScratchDir dir;
  const fs::path scene_path = write_scene(dir, c);
  if (c.cli_args.find("--max-memory") != std::string::npos) volren::set_max_host_bytes(1 << 20);
  const auto e = expect_error(c, c.scene_category.value_or(c.category), [&] {
    const volren::Scene s = volren::load_scene(scene_path);
    (void)renderer_.render(s.passes, s.camera, s.width, s.height);
  });
  volren::set_max_host_bytes(0);
  if (e) {
    EXPECT_TRUE(contains(e->what(), c.scene_what)) << c.name << ": " << e->what();
  }
  expect_usable();
}

#if defined(VOLREN_CLI_PATH)

using volren::test::CliRun;
using volren::test::run_cli;
using volren::test::shell_quote;

TEST_P(BadInput, Cli) {
  const Case& c = cases()[GetParam()];
  if (!c.scene && !c.cli_only) GTEST_SKIP() << c.name << " cannot be expressed on the command line";
  ScratchDir dir;
  const fs::path scene_path = write_scene(dir, c);
  const fs::path out = dir / "out.npy";
  const CliRun r = run_cli(dir, "render " + shell_quote(scene_path.string()) + " -o " +
                                       shell_quote(out.string()) + " " + c.cli_args);
  EXPECT_EQ(r.exit_code, c.cli_exit) << c.name << ": " << r.err;
  EXPECT_TRUE(contains(r.err, "volren: error: ")) << c.name << ": " << r.err;
  EXPECT_TRUE(contains(r.err, c.scene_what)) << c.name << ": " << r.err;
  EXPECT_FALSE(fs::exists(out)) << c.name << ": an output was written";
}

TEST(BadInputCli, ValidSceneRendersAfterTheBattery) {
  ScratchDir dir;
  const fs::path scene_path = write_scene(dir, Case{.name = "valid"});
  const fs::path out = dir / "out.npy";
  const CliRun r = run_cli(dir, "render " + shell_quote(scene_path.string()) + " -o " + shell_quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The CLI renders what the API renders for the twin scene (bit for bit: same CPU code).
  Renderer renderer{volren::RendererOptions{volren::Backend::cpu, 0, 0}};
  const Image api = renderer.render(valid_pass(), valid_camera(), kWidth, kHeight);
  const Image cli = volren::read_npy(out);
  ASSERT_EQ(cli.rgba.size(), api.rgba.size());
  double max_diff = 0;
  for (std::size_t i = 0; i < api.rgba.size(); ++i) {
    max_diff = std::max(max_diff, static_cast<double>(std::abs(api.rgba[i] - cli.rgba[i])));
  }
  EXPECT_LT(max_diff, 1e-6);
}

#endif  // VOLREN_CLI_PATH

INSTANTIATE_TEST_SUITE_P(Battery, BadInput, ::testing::Range<std::size_t>(0, cases().size()),
                         [](const auto& info) { return std::string(cases()[info.param].name); });

#if defined(VOLREN_CLI_PATH)

// "invalid_argument" -> "volren:invalidArgument", as the MEX names its error identifiers.
std::string mex_identifier(ErrorCategory category) {
  std::string id = "volren:";
  bool upper = false;
  for (const char* p = volren::to_string(category); *p != '\0'; ++p) {
    if (*p == '_') {
      upper = true;
    } else {
      id += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(*p))) : *p;
      upper = false;
    }
  }
  return id;
}

// One Octave session runs every case: each breaks a fresh renderer, renders, prints the error
// identifier, then restores the renderer's properties and renders again, which must give the
// bits of the first valid render.
TEST(BadInputMex, ToolboxErrorIdentifiersAndRendererStaysUsable) {
  // The MEX is built next to the CLI: <build>/cli/volren -> <build>/matlab/volren_mex.mex.
  const fs::path mex_dir = fs::path(VOLREN_CLI_PATH).parent_path().parent_path() / "matlab";
  if (!fs::exists(mex_dir / "volren_mex.mex")) {
    GTEST_SKIP() << "no Octave MEX in this build (" << mex_dir << ")";
  }
  if (std::system("command -v octave-cli >/dev/null 2>&1") != 0) GTEST_SKIP() << "no octave-cli";
  ScratchDir dir;
  std::string m = "1;\n";
  m += "addpath('" + (fs::path(VOLREN_SOURCE_DIR) / "matlab").string() + "');\n";
  m += "addpath('" + mex_dir.string() + "');\n";
  m += R"(warning('off', 'all');
function r = restore(r, d)
  r.FocalLength = 3; r.DistanceToObject = 6; r.OpacityThreshold = 0.95;
  r.LightSources = LightSource([0 15 -15], [1 1 1]); r.Color = [1 1 1];
  r.FactorEmission = 1; r.FactorAbsorption = 3; r.FactorReflection = 1; r.CameraXOffset = 0;
  r.ElementSizeUm = [1 1 1]; r.RotationMatrix = eye(3); r.ImageResolution = [9 7];
  v = Volume(d); r.VolumeEmission = v; r.VolumeAbsorption = v; r.VolumeReflection = Volume(1);
  r.resetGradientVolumes(); r.VolumeIllumination = Volume(HenyeyGreenstein(4, 0.5));
  r.AllowNonFinite = false;
end
[x, y, z] = ndgrid(((0:3) + 0.5) / 4 - 0.5, ((0:3) + 0.5) / 4 - 0.5, ((0:2) + 0.5) / 3 - 0.5);
d = single(exp(-6 * (x.^2 + y.^2 + z.^2)));
ref = restore(VolumeRender('Backend', 'cpu'), d).render();
)";
  std::size_t n = 0;
  for (const Case& c : cases()) {
    if (c.mex.empty()) continue;
    ++n;
    m += "r = restore(VolumeRender('Backend', 'cpu'), d);\ntry\n  " + c.mex +
         "\n  r.render();\n  printf('" + c.name + " no-error\\n');\ncatch e\n  printf('" + c.name +
         " %s\\n', e.identifier);\nend\nr = restore(r, d);\nprintf('" + c.name +
         " usable %d\\n', isequal(r.render(), ref));\n";
  }
  const fs::path script = dir.write("battery.m", m);
  const fs::path out = dir / "out.txt";
  const std::string cmd = "octave-cli --no-gui --norc --quiet --eval \"run('" + script.string() +
                          "')\" >" + shell_quote(out.string()) + " 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string text = ScratchDir::read(out);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  for (const Case& c : cases()) {
    if (c.mex.empty()) continue;
    const std::string expected = c.name + " " + mex_identifier(c.category) + "\n";
    EXPECT_TRUE(contains(text, expected)) << c.name << ": expected " << expected << text;
    EXPECT_TRUE(contains(text, c.name + " usable 1\n")) << c.name << ": " << text;
  }
  EXPECT_GE(n, 15u);
}

#endif  // VOLREN_CLI_PATH

}  // namespace

// --- inputs the fuzzers found (fuzz/regressions/<target>/) ----------------------------------
// Each file once crashed, leaked or tripped a sanitizer in fuzz_<target>; it is fed here through
// the same entry point. Anything but success or volren::Error fails; the sanitizer job
// (scripts/sanitize) turns a leak or memory error into a failure too.
namespace {

void replay(const std::string& target, const fs::path& file) {
  const std::string bytes = ScratchDir::read(file);
  ScratchDir dir;
  try {
    if (target == "scene") {
      const volren::Scene s = volren::parse_scene(bytes, dir.path());
      Renderer r{volren::RendererOptions{volren::Backend::cpu, 1, 0}};
      (void)r.render(s.passes, s.camera, std::min(s.width, 8), std::min(s.height, 8));
    } else if (target == "npy") {
      (void)volren::read_npy(dir.write("in.npy", bytes));
    } else if (target == "nrrd") {
      (void)volren::read_nrrd(dir.write("in.nrrd", bytes));
    } else if (target == "tiff") {
      (void)volren::read_tiff_stack(dir.write("in.tif", bytes));
    } else if (target == "nifti") {
      (void)volren::read_nifti(dir.write("in.nii", bytes));
    } else if (target == "hdf5") {
      const fs::path p = dir.write("in.h5", bytes);
      for (const std::string& name : volren::list_hdf5_datasets(p)) (void)volren::read_hdf5(p, name);
    } else {
      ADD_FAILURE() << "no replay for fuzz target " << target;
    }
  } catch (const volren::Error&) {
    // A clear error is the expected outcome for most of them.
  }
}

TEST(FuzzRegressions, EveryFoundInputIsHandled) {
  const fs::path root = fs::path(VOLREN_SOURCE_DIR) / "fuzz" / "regressions";
  // The fuzz targets' host-memory limit (fuzz/fuzz_support.hpp), so sizes hit the same checks.
  volren::set_max_host_bytes(std::size_t{16} << 20);
  struct Restore {
    ~Restore() { volren::set_max_host_bytes(0); }
  } restore;
  std::size_t count = 0;
  for (const auto& target : fs::directory_iterator(root)) {
    for (const auto& file : fs::directory_iterator(target.path())) {
      SCOPED_TRACE(file.path().string());
      replay(target.path().filename().string(), file.path());
      ++count;
    }
  }
  EXPECT_GE(count, 2u);
}

// The scene parser used to let nlohmann's out_of_range escape for numbers beyond double.
TEST(FuzzRegressions, NumberBeyondDoubleIsASceneError) {
  try {
    (void)volren::parse_scene(R"({"image": {"width": 1e400, "height": 2}})", ".");
    ADD_FAILURE() << "parsed";
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
    EXPECT_EQ(e.argument(), "scene");
    EXPECT_TRUE(contains(e.what(), "number overflow")) << e.what();
  }
}

// read_nrrd used to hand any file to nrrdLoad, whose plain-text reader leaks per call.
TEST(FuzzRegressions, NrrdReaderAcceptsOnlyNrrdFiles) {
  if (!volren::have_nrrd()) GTEST_SKIP() << "no NRRD support in this build";
  ScratchDir dir;
  for (const char* text : {"6.\n;;", "1 2 3\n4 5 6\n", "P2\n1 1\n255\n7\n"}) {
    const fs::path p = dir.write("t.nrrd", text);
    try {
      (void)volren::read_nrrd(p);
      ADD_FAILURE() << "read " << text;
    } catch (const volren::Error& e) {
      EXPECT_EQ(e.category(), ErrorCategory::io);
      EXPECT_TRUE(contains(e.what(), "not a NRRD file")) << e.what();
    }
  }
}

// read_nifti let libnifti allocate nvox * nbyper from the header before any check. The header
// is refused before that now (its vox_offset is not a byte offset either).
TEST(FuzzRegressions, NiftiDataSizeIsCheckedBeforeLibniftiAllocates) {
  if (!volren::have_nifti()) GTEST_SKIP() << "no NIfTI support in this build";
  const fs::path p = fs::path(VOLREN_SOURCE_DIR) / "fuzz" / "regressions" / "nifti" /
                     "header_claims_10GB.nii";
  volren::set_max_host_bytes(std::size_t{1} << 30);
  struct Restore {
    ~Restore() { volren::set_max_host_bytes(0); }
  } restore;
  try {
    (void)volren::read_nifti(p);
    ADD_FAILURE() << "read";
  } catch (const volren::Error& e) {
    EXPECT_TRUE(e.category() == ErrorCategory::io ||
                e.category() == ErrorCategory::invalid_argument)
        << e.what();
    EXPECT_EQ(e.argument(), p.string());
  }
}

// A header whose data file list came out empty divided the claim by zero data files.
TEST(FuzzRegressions, NrrdHeaderNamingNoDataFileIsAnError) {
  if (!volren::have_nrrd()) GTEST_SKIP() << "no NRRD support in this build";
  const fs::path p = fs::path(VOLREN_SOURCE_DIR) / "fuzz" / "regressions" / "nrrd" /
                     "header_names_no_data_file.nrrd";
  try {
    (void)volren::read_nrrd(p);
    ADD_FAILURE() << "read";
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.argument(), p.string()) << e.what();
  }
}

// A NRRD header's sizes are checked against its data before teem allocates them.
TEST(FuzzRegressions, NrrdHeaderSizeIsCheckedBeforeTeemAllocates) {
  if (!volren::have_nrrd()) GTEST_SKIP() << "no NRRD support in this build";
  ScratchDir dir;
  const fs::path p = dir.write(
      "big.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 100000 100000 100000\nendian: little\n"
      "encoding: raw\n\n1234");
  try {
    (void)volren::read_nrrd(p);
    ADD_FAILURE() << "read";
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::io) << e.what();
    EXPECT_EQ(e.argument(), p.string());
    EXPECT_TRUE(contains(e.what(), "claims 100000x100000x100000 float32")) << e.what();
    EXPECT_TRUE(contains(e.what(), "holds 4 bytes")) << e.what();
  }
}

}  // namespace
