// Picking one volume from files that hold several (ImageJ hyperstacks, RGB TIFF pages, 4-D
// NIfTI, HDF5 datasets of more than three axes), folders and patterns of TIFF slices, scene
// keys for each, `volren info` (text and JSON) describing them, spacing sources and units, and
// the warning for passes of different physical extents. Files are written here with libtiff,
// libnifti2 and libhdf5; the values expected are the ones written.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "support/scratch_dir.hpp"
#include "test_formats_common.hpp"
#include "volren/formats.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

#if VOLREN_HAVE_TIFF
#include <tiffio.h>
#endif
#if VOLREN_HAVE_NIFTI
#include <nifti2_io.h>
#endif
#if VOLREN_HAVE_HDF5
#include <hdf5.h>
#endif

namespace {

namespace fs = std::filesystem;
using volren::Dims;
using volren::ErrorCategory;
using volren::SpacingSource;
using volren::Vec3;
using volren::VolumePick;
using volren::test::expect_error;
using volren::test::ScratchDir;
using volren::test::shell_quote;

constexpr Dims kDims{5, 3, 4};

// The value written at voxel (i, j, k) of the volume at (a, b): channel/time, or HDF5 index.
double value_at(std::size_t a, std::size_t b, std::size_t i, std::size_t j, std::size_t k) {
  return static_cast<double>(i + 8 * j + 32 * k + 128 * a + 512 * b);
}

// Expects `v` to be kDims (or `d`) of T holding value_at(a, b, ...).
template <class T>
void expect_values(const volren::Volume& v, std::size_t a, std::size_t b, Dims d = kDims) {
  ASSERT_EQ(v.dims(), d);
  const auto data = v.view<T>();
  std::size_t wrong = 0;
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) {
        if (static_cast<double>(data[i + d.x * (j + d.y * k)]) != value_at(a, b, i, j, k)) ++wrong;
      }
  EXPECT_EQ(wrong, 0u) << "of " << d.count() << " voxels (a " << a << ", b " << b << ")";
}

#if VOLREN_HAVE_TIFF

// One TIFF page of kDims.x x kDims.y 16-bit samples (value(i, j, s) for sample s).
template <class F>
void write_page(TIFF* t, std::uint16_t samples, const std::string& description, F value) {
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(kDims.x));
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(kDims.y));
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16);
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, samples);
  TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, samples >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(t, TIFFTAG_XRESOLUTION, 2.0f);  // 0.5 per pixel
  TIFFSetField(t, TIFFTAG_YRESOLUTION, 4.0f);  // 0.25
  TIFFSetField(t, TIFFTAG_RESOLUTIONUNIT, RESUNIT_NONE);
  if (!description.empty()) TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION, description.c_str());
  std::vector<std::uint16_t> row(kDims.x * samples);
  for (std::uint32_t j = 0; j < kDims.y; ++j) {
    for (std::size_t i = 0; i < kDims.x; ++i)
      for (std::size_t s = 0; s < samples; ++s)
        row[i * samples + s] = static_cast<std::uint16_t>(value(i, j, s));
    ASSERT_GE(TIFFWriteScanline(t, row.data(), j, 0), 0);
  }
  ASSERT_TRUE(TIFFWriteDirectory(t));
}

// An ImageJ hyperstack of `channels` x kDims.z slices x `frames`, pages in czt order, with
// page (c, z, t) holding value_at(c, t, i, j, z). No z spacing in its description.
void write_hyperstack(const fs::path& path, std::size_t channels, std::size_t frames) {
  TIFF* t = TIFFOpen(path.c_str(), "w");
  ASSERT_NE(t, nullptr);
  const std::string description =
      "ImageJ=1.54f\nimages=" + std::to_string(channels * kDims.z * frames) +
      "\nchannels=" + std::to_string(channels) + "\nslices=" + std::to_string(kDims.z) +
      "\nframes=" + std::to_string(frames) + "\nhyperstack=true\nmode=composite\nunit=micron\n";
  bool first = true;
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t z = 0; z < kDims.z; ++z)
      for (std::size_t c = 0; c < channels; ++c) {
        write_page(t, 1, first ? description : "", [&](std::size_t i, std::size_t j, std::size_t) {
          return value_at(c, f, i, j, z);
        });
        first = false;
      }
  TIFFClose(t);
}

TEST(FormatsPicks, ImageJHyperstackChannelAndTime) {
  ScratchDir dir;
  write_hyperstack(dir / "h.tif", 2, 3);
  for (std::size_t c = 0; c < 2; ++c)
    for (std::size_t f = 0; f < 3; ++f) {
      VolumePick pick;
      pick.channel = c;
      pick.time = f;
      const volren::LoadedVolume v = volren::read_tiff_stack(dir / "h.tif", pick);
      expect_values<std::uint16_t>(v.volume, c, f);
      EXPECT_EQ(v.layout.kind, "ImageJ hyperstack");
      EXPECT_EQ(v.layout.channels, 2u);
      EXPECT_EQ(v.layout.times, 3u);
      EXPECT_EQ(v.layout.pages, 24u);
      EXPECT_EQ(v.layout.picked, pick);
    }
  VolumePick time_only;
  time_only.time = 0;
  expect_error([&] { volren::read_tiff_stack(dir / "h.tif", time_only); },
               ErrorCategory::invalid_argument,
               {"channel", (dir / "h.tif").string(), "2 channels", "\"channel\": 0..1"});
  VolumePick far;
  far.channel = 1;
  far.time = 3;
  expect_error([&] { volren::read_tiff_stack(dir / "h.tif", far); },
               ErrorCategory::invalid_argument, {"time", "must be in 0..2", "got 3"});
  VolumePick index;
  index.index = std::vector<std::size_t>{0};
  expect_error([&] { volren::read_tiff_stack(dir / "h.tif", index); },
               ErrorCategory::invalid_argument, {"index", "HDF5"});
}

TEST(FormatsPicks, TiffWithoutZSpacingMarksItAssumed) {
  ScratchDir dir;
  write_hyperstack(dir / "h.tif", 1, 2);
  VolumePick pick;
  pick.time = 1;
  const volren::LoadedVolume v = volren::read_tiff_stack(dir / "h.tif", pick);
  expect_values<std::uint16_t>(v.volume, 0, 1);
  EXPECT_EQ(v.spacing, (Vec3{0.5f, 0.25f, 0.5f}));  // 1/XResolution, 1/YResolution, z = x
  EXPECT_EQ(v.spacing_source[0], SpacingSource::file);
  EXPECT_EQ(v.spacing_source[1], SpacingSource::file);
  EXPECT_EQ(v.spacing_source[2], SpacingSource::assumed);
  EXPECT_NE(v.spacing_note.find("no z spacing"), std::string::npos) << v.spacing_note;
  EXPECT_EQ(v.file_unit, "micron");
}

TEST(FormatsPicks, RgbPagesPickASample) {
  ScratchDir dir;
  TIFF* t = TIFFOpen((dir / "rgb.tif").c_str(), "w");
  ASSERT_NE(t, nullptr);
  for (std::size_t z = 0; z < kDims.z; ++z) {
    write_page(t, 3, "", [&](std::size_t i, std::size_t j, std::size_t s) {
      return value_at(s, 0, i, j, z);
    });
  }
  TIFFClose(t);
  for (std::size_t s = 0; s < 3; ++s) {
    VolumePick pick;
    pick.channel = s;
    const volren::LoadedVolume v = volren::read_tiff_stack(dir / "rgb.tif", pick);
    expect_values<std::uint16_t>(v.volume, s, 0);
    EXPECT_EQ(v.layout.samples_per_pixel, 3u);
    EXPECT_EQ(v.layout.channels, 3u);
  }
  expect_error([&] { volren::read_tiff_stack(dir / "rgb.tif"); }, ErrorCategory::invalid_argument,
               {"channel", "3 samples per pixel", "\"channel\": 0..2"});
  VolumePick four;
  four.channel = 3;
  expect_error([&] { volren::read_tiff_stack(dir / "rgb.tif", four); },
               ErrorCategory::invalid_argument, {"channel", "must be in 0..2"});
}

// Slice files of one 2-D page each: file k holds value_at(0, 0, i, j, order[k]).
void write_slice(const fs::path& path, std::size_t z, std::uint32_t width = kDims.x) {
  TIFF* t = TIFFOpen(path.c_str(), "w");
  ASSERT_NE(t, nullptr);
  if (width == kDims.x) {
    write_page(t, 1, "",
               [&](std::size_t i, std::size_t j, std::size_t) { return value_at(0, 0, i, j, z); });
  } else {
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, width);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, 1u);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    std::vector<std::uint16_t> row(width);
    ASSERT_GE(TIFFWriteScanline(t, row.data(), 0, 0), 0);
    ASSERT_TRUE(TIFFWriteDirectory(t));
  }
  TIFFClose(t);
}

TEST(FormatsPicks, FolderAndPatternOfSlicesInNaturalOrder) {
  ScratchDir dir;
  fs::create_directories(dir / "slices");
  // Natural order: 2 < 9 < 10 < 011 (by value); a plain sort would put 011 and 10 before 2.
  const char* names[] = {"img_2.tif", "img_9.tif", "img_10.tif", "img_011.tif"};
  for (std::size_t z = 0; z < kDims.z; ++z) write_slice(dir / "slices" / names[z], z);
  dir.write("slices/notes.txt", "not a slice");

  const volren::LoadedVolume v = volren::read_tiff_stack(dir / "slices");
  expect_values<std::uint16_t>(v.volume, 0, 0);
  EXPECT_EQ(v.layout.kind, "TIFF slices");
  ASSERT_EQ(v.layout.slice_files.size(), 4u);
  EXPECT_EQ(fs::path(v.layout.slice_files[3]).filename(), "img_011.tif");
  EXPECT_EQ(v.spacing, (Vec3{0.5f, 0.25f, 0.5f}));
  EXPECT_EQ(v.spacing_source[2], SpacingSource::assumed);

  const volren::LoadedVolume p = volren::read_tiff_stack(dir / "slices" / "img_*.tif");
  expect_values<std::uint16_t>(p.volume, 0, 0);

  // A scene entry names the folder the same way.
  const std::string scene = R"({"image": {"width": 4, "height": 4},
    "volumes": {"s": {"tiff": "slices/img_*.tif", "dims": [5, 3, 4]}},
    "passes": [{"emission": "s", "absorption": "s"}]})";
  const volren::Scene s = volren::parse_scene(scene, dir.path());
  expect_values<std::uint16_t>(s.volumes.at("s"), 0, 0);

  expect_error([&] { volren::read_tiff_stack(dir / "slices" / "none_*.tif"); }, ErrorCategory::io,
               {"no file matches none_*.tif"});
  fs::create_directories(dir / "empty");
  expect_error([&] { volren::read_tiff_stack(dir / "empty"); }, ErrorCategory::io,
               {"holds no .tif/.tiff files"});

  // Every slice must match the first, be one page, and be a regular file.
  fs::create_directories(dir / "bad_size");
  write_slice(dir / "bad_size" / "a1.tif", 0);
  write_slice(dir / "bad_size" / "a2.tif", 1, 7);
  expect_error([&] { volren::read_tiff_stack(dir / "bad_size"); }, ErrorCategory::invalid_argument,
               {(dir / "bad_size" / "a2.tif").string(), "7x1", "5x3", "must match"});
  fs::create_directories(dir / "paged");
  write_slice(dir / "paged" / "a1.tif", 0);
  volren::write_tiff_stack(dir / "paged" / "a2.tif",
                           volren::test::coded_volume<std::uint16_t>(kDims));
  expect_error([&] { volren::read_tiff_stack(dir / "paged"); }, ErrorCategory::invalid_argument,
               {(dir / "paged" / "a2.tif").string(), "has 4 pages", "one 2-D image"});
  fs::create_directories(dir / "fifo");
  write_slice(dir / "fifo" / "a1.tif", 0);
  ASSERT_EQ(mkfifo((dir / "fifo" / "a2.tif").c_str(), 0600), 0);
  expect_error([&] { volren::read_tiff_stack(dir / "fifo"); }, ErrorCategory::io,
               {(dir / "fifo" / "a2.tif").string(), "not a regular file"});
}

TEST(FormatsPicks, SceneKeysPickAndRoundTrip) {
  ScratchDir dir;
  write_hyperstack(dir / "h.tif", 2, 3);
  const std::string scene = R"({"image": {"width": 4, "height": 4},
    "volumes": {"h": {"tiff": "h.tif", "channel": 1, "time": 2}},
    "passes": [{"emission": "h", "absorption": "h"}]})";
  const volren::Scene s = volren::parse_scene(scene, dir.path());
  expect_values<std::uint16_t>(s.volumes.at("h"), 1, 2);
  const auto& source = std::get<volren::FileSource>(s.sources.at("h"));
  EXPECT_EQ(source.pick.channel, 1u);
  EXPECT_EQ(source.pick.time, 2u);
  // The writer keeps the keys: the scene read back picks the same volume.
  const volren::Scene back = volren::parse_scene(volren::scene_to_json(s), dir.path());
  EXPECT_EQ(std::get<volren::FileSource>(back.sources.at("h")), source);
  expect_values<std::uint16_t>(back.volumes.at("h"), 1, 2);

  const auto parse = [&](const std::string& entry) {
    volren::parse_scene(R"({"image": {"width": 4, "height": 4}, "volumes": {"h": )" + entry +
                            R"(}, "passes": [{"emission": "h", "absorption": "h"}]})",
                        dir.path());
  };
  expect_error([&] { parse(R"({"tiff": "h.tif", "time": 0})"); }, ErrorCategory::invalid_argument,
               {"volumes.h.channel", "2 channels", "\"channel\": 0..1"});
  expect_error([&] { parse(R"({"tiff": "h.tif", "channel": 2, "time": 0})"); },
               ErrorCategory::invalid_argument, {"volumes.h.channel", "must be in 0..1"});
  expect_error([&] { parse(R"({"tiff": "h.tif", "channel": -1, "time": 0})"); },
               ErrorCategory::invalid_argument, {"volumes.h.channel"});
  expect_error([&] { parse(R"({"tiff": "h.tif", "index": [0]})"); },
               ErrorCategory::invalid_argument, {"volumes.h.index", "channel, time, dims"});
}

#endif  // VOLREN_HAVE_TIFF

#if VOLREN_HAVE_NIFTI

// A 4-D (or 5-D) float32 NIfTI-1 of kDims x `times` x `components`: volume (t, c) holds
// value_at(t, c, ...); pixdim 2 2 3 mm and a qform.
void write_nifti_4d(const fs::path& path, std::int64_t times, std::int64_t components) {
  const std::int64_t dims[8] = {
      components > 1 ? 5 : 4, kDims.x, kDims.y, kDims.z, times, components, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, DT_FLOAT32, 1);
  ASSERT_NE(nim, nullptr);
  float* p = static_cast<float*>(nim->data);
  for (std::int64_t c = 0; c < components; ++c)
    for (std::int64_t t = 0; t < times; ++t)
      for (std::size_t k = 0; k < kDims.z; ++k)
        for (std::size_t j = 0; j < kDims.y; ++j)
          for (std::size_t i = 0; i < kDims.x; ++i)
            *p++ = static_cast<float>(
                value_at(static_cast<std::size_t>(t), static_cast<std::size_t>(c), i, j, k));
  nim->pixdim[1] = nim->dx = 2.0f;
  nim->pixdim[2] = nim->dy = 2.0f;
  nim->pixdim[3] = nim->dz = 3.0f;
  nim->xyz_units = NIFTI_UNITS_MM;
  nim->qform_code = NIFTI_XFORM_SCANNER_ANAT;
  nim->quatern_b = nim->quatern_c = nim->quatern_d = 0.0;
  nim->qfac = 1.0;
  ASSERT_EQ(nifti_set_filenames(nim, path.c_str(), 0, 1), 0);
  nim->nifti_type = NIFTI_FTYPE_NIFTI1_1;
  nifti_image_write(nim);
  nifti_image_free(nim);
}

TEST(FormatsPicks, NiftiTimePointAndComponentWithUnitsAndOrientation) {
  ScratchDir dir;
  write_nifti_4d(dir / "fmri.nii", 3, 1);
  for (std::size_t t = 0; t < 3; ++t) {
    VolumePick pick;
    pick.time = t;
    const volren::LoadedVolume v = volren::read_nifti(dir / "fmri.nii", pick);
    expect_values<float>(v.volume, t, 0);
    EXPECT_EQ(v.layout.times, 3u);
    EXPECT_EQ(v.spacing, (Vec3{2000.0f, 2000.0f, 3000.0f}));  // µm inside volren
    EXPECT_EQ(v.file_spacing, (Vec3{2.0f, 2.0f, 3.0f}));      // as the file has them
    EXPECT_EQ(v.file_unit, "mm");
    ASSERT_EQ(v.notes.size(), 1u);
    EXPECT_NE(v.notes[0].find("qform"), std::string::npos) << v.notes[0];
    EXPECT_NE(v.notes[0].find("not applied"), std::string::npos) << v.notes[0];
  }
  expect_error([&] { volren::read_nifti(dir / "fmri.nii"); }, ErrorCategory::invalid_argument,
               {"time", "3 time points", "\"time\": 0..2"});
  VolumePick far;
  far.time = 3;
  expect_error([&] { volren::read_nifti(dir / "fmri.nii", far); }, ErrorCategory::invalid_argument,
               {"time", "must be in 0..2", "got 3"});

  write_nifti_4d(dir / "vec.nii", 2, 3);
  VolumePick both;
  both.time = 1;
  both.channel = 2;
  expect_values<float>(volren::read_nifti(dir / "vec.nii", both).volume, 1, 2);

  const std::string scene = R"({"image": {"width": 4, "height": 4},
    "volumes": {"f": {"nifti": "fmri.nii", "time": 2}},
    "passes": [{"emission": "f", "absorption": "f"}]})";
  const volren::Scene s = volren::parse_scene(scene, dir.path());
  expect_values<float>(s.volumes.at("f"), 2, 0);
}

#endif  // VOLREN_HAVE_NIFTI

#if VOLREN_HAVE_HDF5

// A float32 dataset of shape (2, 3, nz, ny, nx): block (a, b) holds value_at(a, b, ...).
void write_hdf5_5d(const fs::path& path) {
  const hsize_t shape[5] = {2, 3, kDims.z, kDims.y, kDims.x};
  std::vector<float> data;
  for (std::size_t a = 0; a < 2; ++a)
    for (std::size_t b = 0; b < 3; ++b)
      for (std::size_t k = 0; k < kDims.z; ++k)
        for (std::size_t j = 0; j < kDims.y; ++j)
          for (std::size_t i = 0; i < kDims.x; ++i)
            data.push_back(static_cast<float>(value_at(a, b, i, j, k)));
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t space = H5Screate_simple(5, shape, nullptr);
  const hid_t ds =
      H5Dcreate2(file, "/series", H5T_IEEE_F32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
  H5Dclose(ds);
  H5Sclose(space);
  H5Fclose(file);
}

TEST(FormatsPicks, Hdf5IndexPicksABlock) {
  ScratchDir dir;
  write_hdf5_5d(dir / "s.h5");
  for (std::size_t a = 0; a < 2; ++a)
    for (std::size_t b = 0; b < 3; ++b) {
      VolumePick pick;
      pick.index = std::vector<std::size_t>{a, b};
      const volren::LoadedVolume v = volren::read_hdf5(dir / "s.h5", "/series", pick);
      expect_values<float>(v.volume, a, b);
      EXPECT_EQ(v.layout.extra_axes, (std::vector<std::size_t>{2, 3}));
    }
  expect_error([&] { volren::read_hdf5(dir / "s.h5", "/series"); }, ErrorCategory::invalid_argument,
               {"index", "(2, 3, 4, 3, 5)", "[0..1, 0..2]"});
  VolumePick short_pick;
  short_pick.index = std::vector<std::size_t>{1};
  expect_error([&] { volren::read_hdf5(dir / "s.h5", "/series", short_pick); },
               ErrorCategory::invalid_argument, {"index", "must have 2 entries"});
  VolumePick far;
  far.index = std::vector<std::size_t>{1, 3};
  expect_error([&] { volren::read_hdf5(dir / "s.h5", "/series", far); },
               ErrorCategory::invalid_argument, {"index[1]", "must be in 0..2"});
  VolumePick channel;
  channel.channel = 0;
  expect_error([&] { volren::read_hdf5(dir / "s.h5", "/series", channel); },
               ErrorCategory::invalid_argument, {"channel", "\"index\""});

  const std::string scene = R"({"image": {"width": 4, "height": 4},
    "volumes": {"v": {"hdf5": "s.h5", "index": [1, 2]}},
    "passes": [{"emission": "v", "absorption": "v"}]})";
  const volren::Scene s = volren::parse_scene(scene, dir.path());
  expect_values<float>(s.volumes.at("v"), 1, 2);
  const volren::Scene back = volren::parse_scene(volren::scene_to_json(s), dir.path());
  EXPECT_EQ(std::get<volren::FileSource>(back.sources.at("v")).pick.index,
            (std::vector<std::size_t>{1, 2}));
  expect_error(
      [&] {
        volren::parse_scene(R"({"image": {"width": 4, "height": 4},
          "volumes": {"v": {"hdf5": "s.h5", "index": [1, 5]}},
          "passes": [{"emission": "v", "absorption": "v"}]})",
                            dir.path());
      },
      ErrorCategory::invalid_argument, {"volumes.v.index[1]", "must be in 0..2"});
}

#endif  // VOLREN_HAVE_HDF5

#if defined(VOLREN_CLI_PATH) && VOLREN_HAVE_TIFF

TEST(FormatsPicks, InfoDescribesAndPrintsTheKeys) {
  ScratchDir dir;
  write_hyperstack(dir / "h.tif", 2, 3);
  const volren::test::CliRun text =
      volren::test::run_cli(dir, "info " + shell_quote((dir / "h.tif").string()));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("ImageJ hyperstack"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("2 x 4 x 3 (c, z, t)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("\"channel\": 0..1, \"time\": 0..2"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("spacing 0.5 0.25 (x, y; resolution tags) 0.5 (z; assumed: no z "
                          "spacing in the file; z = x)"),
            std::string::npos)
      << text.out;

  const volren::test::CliRun js =
      volren::test::run_cli(dir, "info --json " + shell_quote((dir / "h.tif").string()));
  ASSERT_EQ(js.exit_code, 0) << js.err;
  const nlohmann::json j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j["format"], "tiff");
  ASSERT_EQ(j["volumes"].size(), 1u);
  const nlohmann::json& v = j["volumes"][0];
  EXPECT_EQ(v["kind"], "ImageJ hyperstack");
  EXPECT_EQ(v["channels"], 2);
  EXPECT_EQ(v["times"], 3);
  EXPECT_EQ(v["dims"], (nlohmann::json{5, 3, 4}));
  EXPECT_EQ(v["spacing_source"], (nlohmann::json{"file", "file", "assumed"}));
  ASSERT_EQ(v["picks"].size(), 2u);
  EXPECT_EQ(v["picks"][0]["key"], "channel");
  EXPECT_EQ(v["picks"][0]["scene"], "\"channel\": 0..1");
  EXPECT_EQ(v["read"], (nlohmann::json{{"channel", 0}, {"time", 0}}));
  // Channel 0, time 0 spans value_at(0, 0, ...) = 0 .. 4 + 16 + 96.
  EXPECT_EQ(v["range"], (nlohmann::json{0.0, 116.0}));
  // The auto window (percentiles, tests/test_windows.cpp) lies within the range.
  ASSERT_EQ(v["auto_window"].size(), 2u);
  EXPECT_GE(v["auto_window"][0].get<double>(), 0.0);
  EXPECT_LT(v["auto_window"][0].get<double>(), v["auto_window"][1].get<double>());
  EXPECT_LE(v["auto_window"][1].get<double>(), 116.0);

  fs::create_directories(dir / "slices");
  for (std::size_t z = 0; z < kDims.z; ++z) {
    write_slice(dir / "slices" / ("s" + std::to_string(z) + ".tif"), z);
  }
  const volren::test::CliRun folder =
      volren::test::run_cli(dir, "info --json " + shell_quote((dir / "slices").string()));
  ASSERT_EQ(folder.exit_code, 0) << folder.err;
  const nlohmann::json f = nlohmann::json::parse(folder.out);
  EXPECT_EQ(f["volumes"][0]["kind"], "TIFF slices");
  EXPECT_EQ(f["volumes"][0]["slice_files"].size(), 4u);
}

#endif

#if defined(VOLREN_CLI_PATH) && VOLREN_HAVE_NIFTI

TEST(FormatsPicks, InfoShowsNiftiUnitsAndOrientation) {
  ScratchDir dir;
  write_nifti_4d(dir / "fmri.nii", 2, 1);
  const volren::test::CliRun r =
      volren::test::run_cli(dir, "info " + shell_quote((dir / "fmri.nii").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("pick with \"time\": 0..1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("spacing 2000 2000 3000 (x, y, z; pixdim), in the file 2 2 3 mm"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("note: qform"), std::string::npos) << r.out;
  const volren::test::CliRun js =
      volren::test::run_cli(dir, "info --json " + shell_quote((dir / "fmri.nii").string()));
  ASSERT_EQ(js.exit_code, 0) << js.err;
  const nlohmann::json v = nlohmann::json::parse(js.out)["volumes"][0];
  EXPECT_EQ(v["file_unit"], "mm");
  EXPECT_EQ(v["file_spacing"], (nlohmann::json{2.0, 2.0, 3.0}));
  EXPECT_EQ(v["times"], 2);
}

#endif

// ---- passes of different physical extents ------------------------------------------------

volren::Pass pass_of(Dims dims, Vec3 element_size) {
  volren::Pass p;
  p.emission = volren::Volume::from_vector<float>(dims, std::vector<float>(dims.count(), 0.1f));
  p.absorption = p.emission;
  p.element_size = element_size;
  return p;
}

std::vector<volren::Warning> extent_warnings(const std::vector<volren::Pass>& passes) {
  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  volren::Renderer renderer(options);
  (void)renderer.render(std::span<const volren::Pass>(passes), volren::Camera{}, 8, 8);
  std::vector<volren::Warning> found;
  for (volren::Warning& w : renderer.take_warnings()) {
    if (w.code == "extent_mismatch") found.push_back(w);
  }
  return found;
}

TEST(FormatsPicks, PassesOfDifferentExtentsWarn) {
  // 8 x 8 x 8 at spacing 1 spans 8 x 8 x 8; 8 x 8 x 8 at z spacing 0.2 spans 8 x 8 x 1.6.
  const std::vector<volren::Warning> squashed =
      extent_warnings({pass_of({8, 8, 8}, {1, 1, 1}), pass_of({8, 8, 8}, {1, 1, 0.2f})});
  ASSERT_EQ(squashed.size(), 1u);
  EXPECT_NE(squashed[0].message.find("passes[0] spans 8 x 8 x 8"), std::string::npos)
      << squashed[0].message;
  EXPECT_NE(squashed[0].message.find("passes[1] spans 8 x 8 x 1.6"), std::string::npos)
      << squashed[0].message;
  // Half the voxels at twice the spacing span the same extent: no warning.
  EXPECT_TRUE(
      extent_warnings({pass_of({8, 8, 8}, {1, 1, 1}), pass_of({4, 4, 4}, {2, 2, 2})}).empty());
  EXPECT_TRUE(extent_warnings({pass_of({8, 8, 8}, {1, 1, 0.2f})}).empty());
}

}  // namespace
