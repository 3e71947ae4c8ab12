// Scene files with hdf5, tiff, nrrd and nifti volumes: each renders exactly like the same data
// given as a raw volume with the file's spacing as element_size, relative names resolve against
// the scene file, and entry errors name the key path and the file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "support/scratch_dir.hpp"
#include "test_formats_common.hpp"
#include "volren/formats.hpp"
#include "volren/io.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

#if VOLREN_HAVE_NIFTI
#include <nifti2_io.h>
#endif

namespace {

namespace fs = std::filesystem;
using volren::Dims;
using volren::ErrorCategory;
using volren::Vec3;
using volren::Volume;
using volren::test::expect_error;
using volren::test::ScratchDir;

constexpr Dims kDims{12, 10, 8};
constexpr Vec3 kSpacing{1.0f, 1.5f, 2.0f};

// A soft ellipsoid with an off-centre bright spot: enough structure for gradients and shading.
Volume blob() {
  std::vector<float> v(kDims.count());
  for (std::size_t k = 0; k < kDims.z; ++k)
    for (std::size_t j = 0; j < kDims.y; ++j)
      for (std::size_t i = 0; i < kDims.x; ++i) {
        const double x = (i + 0.5) / kDims.x - 0.5, y = (j + 0.5) / kDims.y - 0.5,
                     z = (k + 0.5) / kDims.z - 0.5;
        const double r2 = (x * x + y * y + z * z) / 0.16;
        const double spot = std::exp(-((x - 0.15) * (x - 0.15) + y * y + z * z) / 0.01);
        v[i + kDims.x * (j + kDims.y * k)] =
            static_cast<float>(std::max(0.0, 1.0 - r2) * 0.6 + 0.4 * spot);
      }
  return Volume::from_vector<float>(kDims, std::move(v));
}

std::string scene_json(const std::string& entry, const std::string& pass_extra = "") {
  return R"({
    "image": {"width": 24, "height": 18},
    "backend": "cpu",
    "camera": {"focal_length": 3.0, "distance": 6.0, "rotate": [[90, 0, 0], [-15, 15, 15]]},
    "lights": [{"position": [2, 4, -6], "color": [1, 1, 1]}],
    "volumes": {
      "v": )" +
         entry + R"(,
      "one": {"constant": 1.0},
      "hg": {"henyey_greenstein": {"size": 8, "g": 0.8}}
    },
    "passes": [{"emission": "v", "absorption": "v", "reflection": "one", "illumination": "hg",
                "opacity_threshold": 0.95)" +
         pass_extra + R"(}]
  })";
}

volren::Image render(const volren::Scene& s) {
  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  options.threads = 2;
  volren::Renderer renderer(options);
  return renderer.render(s.passes, s.camera, s.width, s.height);
}

#if VOLREN_HAVE_NIFTI
void write_nifti_float(const fs::path& path, const Volume& v, Vec3 spacing_um) {
  const Dims d = v.dims();
  const std::int64_t dims[8] = {3,
                                static_cast<std::int64_t>(d.x),
                                static_cast<std::int64_t>(d.y),
                                static_cast<std::int64_t>(d.z),
                                1,
                                1,
                                1,
                                1};
  nifti_image* nim = nifti_make_new_nim(dims, DT_FLOAT32, 1);
  ASSERT_NE(nim, nullptr);
  std::memcpy(nim->data, v.data(), v.bytes());
  nim->pixdim[1] = nim->dx = spacing_um.x / 1000.0;  // in mm: the reader gives µm
  nim->pixdim[2] = nim->dy = spacing_um.y / 1000.0;
  nim->pixdim[3] = nim->dz = spacing_um.z / 1000.0;
  nim->xyz_units = NIFTI_UNITS_MM;
  ASSERT_EQ(nifti_set_filenames(nim, path.c_str(), 0, 1), 0);
  nifti_image_write(nim);
  nifti_image_free(nim);
}
#endif

TEST(FormatsScene, EachFormatRendersLikeTheRawVolume) {
  ScratchDir dir;
  const Volume v = blob();
  volren::write_raw(dir / "v.raw", v);
  const volren::Scene reference =
      volren::parse_scene(scene_json(R"({"raw": "v.raw", "dims": [12, 10, 8], "type": "float32"})",
                                     R"(, "element_size": [1, 1.5, 2])"),
                          dir.path());
  const volren::Image want = render(reference);
  double alpha = 0.0;
  for (std::size_t p = 3; p < want.rgba.size(); p += 4) alpha += want.rgba[p];
  ASSERT_GT(alpha, 10.0) << "the reference image is (nearly) empty";
  // Spacing matters: with unit spacing the box, hence the image, differs.
  const volren::Image unit = render(volren::parse_scene(
      scene_json(R"({"raw": "v.raw", "dims": [12, 10, 8], "type": "float32"})"), dir.path()));
  ASSERT_NE(unit.rgba, want.rgba);

  std::vector<std::pair<std::string, std::string>> entries;
  if (volren::have_hdf5()) {
    volren::write_hdf5(dir / "v.h5", "/anatomy/average_brain", v, &kSpacing);
    entries.push_back({"hdf5", R"({"hdf5": "v.h5", "dataset": "/anatomy/average_brain",
                                   "dims": [12, 10, 8]})"});
  }
  if (volren::have_tiff()) {
    volren::write_tiff_stack(dir / "v.tif", v, &kSpacing);
    entries.push_back({"tiff", R"({"tiff": "v.tif"})"});
  }
  if (volren::have_nrrd()) {
    volren::write_nrrd(dir / "v.nrrd", v, &kSpacing, true);
    entries.push_back({"nrrd", R"({"nrrd": "v.nrrd", "dims": [12, 10, 8]})"});
  }
#if VOLREN_HAVE_NIFTI
  write_nifti_float(dir / "v.nii.gz", v, kSpacing);
  entries.push_back({"nifti", R"({"nifti": "v.nii.gz"})"});
#endif
  // Builds without some format libraries test the others (CI: -DVOLREN_REQUIRE_FORMATS=ON).
  if (entries.empty()) GTEST_SKIP() << "no volume format library in this build";
  for (const auto& [name, entry] : entries) {
    SCOPED_TRACE(name);
    const volren::Scene s = volren::parse_scene(scene_json(entry), dir.path());
    ASSERT_EQ(s.passes.size(), 1u);
    EXPECT_EQ(s.volumes.at("v").dims(), kDims);
    // No element_size in the scene: the pass takes the file's spacing.
    EXPECT_NEAR(s.passes[0].element_size.x, kSpacing.x, 1e-6f);
    EXPECT_NEAR(s.passes[0].element_size.y, kSpacing.y, 1e-6f);
    EXPECT_NEAR(s.passes[0].element_size.z, kSpacing.z, 1e-6f);
    EXPECT_TRUE(s.warnings.empty());
    const volren::Image got = render(s);
    if (name == "nifti") {
      // pixdim is stored in mm as float: the spacing comes back within float rounding.
      ASSERT_EQ(got.rgba.size(), want.rgba.size());
      for (std::size_t i = 0; i < want.rgba.size(); ++i) {
        ASSERT_NEAR(got.rgba[i], want.rgba[i], 1e-5f * (1.0f + std::abs(want.rgba[i]))) << i;
      }
    } else {
      EXPECT_EQ(got.rgba, want.rgba);
    }
    // An explicit element_size wins over the file's.
    const volren::Scene unit_scene =
        volren::parse_scene(scene_json(entry, R"(, "element_size": [1, 1, 1])"), dir.path());
    EXPECT_EQ(unit_scene.passes[0].element_size, (Vec3{1, 1, 1}));
    EXPECT_EQ(render(unit_scene).rgba, unit.rgba);
  }
}

TEST(FormatsScene, RelativeNamesResolveAgainstTheSceneFile) {
  if (!volren::have_nrrd()) GTEST_SKIP() << "NRRD not in this build";
  ScratchDir dir;
  fs::create_directories(dir / "scenes" / "data");
  volren::write_nrrd(dir / "scenes" / "data" / "v.nrrd", blob(), &kSpacing);
  volren::write_text_file(dir / "scenes" / "s.json", scene_json(R"({"nrrd": "data/v.nrrd"})"));
  const volren::Scene s = volren::load_scene(dir / "scenes" / "s.json");
  EXPECT_EQ(s.volumes.at("v").dims(), kDims);
  EXPECT_EQ(s.passes[0].element_size, kSpacing);
}

TEST(FormatsScene, ConversionWarningsReachTheScene) {
  if (!volren::have_nrrd()) GTEST_SKIP() << "NRRD not in this build";
  const std::string unu = volren::test::find_tool({"teem-unu", "unu"});
  if (unu.empty()) GTEST_SKIP() << "teem's unu (teem-apps) is not installed";
  ScratchDir dir;
  volren::write_nrrd(dir / "v.nrrd", blob());
  const auto r = volren::test::run_tool(
      unu + " convert -t double -i " + volren::test::shell_quote((dir / "v.nrrd").string()) +
          " -o " + volren::test::shell_quote((dir / "d.nrrd").string()),
      dir / "log.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const volren::Scene s = volren::parse_scene(scene_json(R"({"nrrd": "d.nrrd"})"), dir.path());
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("float64"), std::string::npos) << s.warnings[0];
  EXPECT_EQ(s.volumes.at("v").type(), volren::SampleType::float32);
}

TEST(FormatsScene, EntryErrorsNameTheKeyAndTheFile) {
  ScratchDir dir;
  const auto parse = [&](const std::string& entry) {
    (void)volren::parse_scene(scene_json(entry), dir.path());
  };
  const std::string missing = (dir / "none.tif").string();
  if (volren::have_tiff()) {
    expect_error([&] { parse(R"({"tiff": "none.tif"})"); }, ErrorCategory::io,
                 {"volumes.v.tiff", missing, "no such file"});
  }
  expect_error([&] { parse(R"({"tiff": "v.tif", "dataset": "/x"})"); },
               ErrorCategory::invalid_argument, {"volumes.v.dataset", "unknown key"});
  expect_error([&] { parse(R"({"nrrd": ""})"); }, ErrorCategory::invalid_argument,
               {"volumes.v.nrrd", "empty"});
  expect_error([&] { parse(R"({"nifti": 3})"); }, ErrorCategory::invalid_argument,
               {"volumes.v.nifti", "expected a string"});
  expect_error([&] { parse(R"({"nrrd": "a.nrrd", "tiff": "b.tif"})"); },
               ErrorCategory::invalid_argument, {"volumes.v", "several sources"});

  if (!volren::have_hdf5()) return;
  volren::write_hdf5(dir / "two.h5", {{"/a", blob(), std::nullopt}, {"/b/c", blob(), kSpacing}});
  volren::write_hdf5(dir / "one.h5", "/only", blob(), &kSpacing);
  const std::string two = (dir / "two.h5").string();
  expect_error([&] { parse(R"({"hdf5": "two.h5", "dataset": "/b/x"})"); },
               ErrorCategory::invalid_argument,
               {"volumes.v.hdf5", two, "no dataset \"/b/x\"", "/a", "/b/c"});
  expect_error([&] { parse(R"({"hdf5": "two.h5"})"); }, ErrorCategory::invalid_argument,
               {"volumes.v.dataset", "required key is missing", two, "2 datasets", "/a, /b/c"});
  expect_error([&] { parse(R"({"hdf5": "two.h5", "datset": "/a"})"); },
               ErrorCategory::invalid_argument, {"volumes.v.datset", "unknown key"});
  expect_error([&] { parse(R"({"hdf5": "two.h5", "dataset": "/a", "dims": [12, 10, 9]})"); },
               ErrorCategory::invalid_argument, {"volumes.v.dims", two, "12x10x8", "12x10x9"});
  expect_error([&] { parse(R"({"hdf5": "two.h5", "dataset": "/a", "dims": [12, 10]})"); },
               ErrorCategory::invalid_argument, {"volumes.v.dims", "[x, y, z]"});
  expect_error([&] { parse(R"({"hdf5": "two.h5", "dataset": "/a", "dims": [12, 0, 8]})"); },
               ErrorCategory::invalid_argument, {"volumes.v.dims[1]"});
  // One dataset: "dataset" may be left out.
  const volren::Scene s = volren::parse_scene(scene_json(R"({"hdf5": "one.h5"})"), dir.path());
  EXPECT_EQ(s.volumes.at("v").dims(), kDims);
  EXPECT_EQ(s.passes[0].element_size, kSpacing);
}

}  // namespace
