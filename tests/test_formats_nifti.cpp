// NIfTI: NIfTI-1 and NIfTI-2 files (.nii, .nii.gz, .hdr/.img) written through libnifti2's C
// API and by nifti_tool (copies, header edits, new images) read back; scaling, units, errors.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "support/scratch_dir.hpp"
#include "test_formats_common.hpp"
#include "volren/formats.hpp"

#if VOLREN_HAVE_NIFTI
#include <nifti2_io.h>
#include <zlib.h>
#endif

namespace {

namespace fs = std::filesystem;
using volren::Dims;
using volren::ErrorCategory;
using volren::SampleType;
using volren::Vec3;
using volren::test::code;
using volren::test::expect_coded;
using volren::test::expect_error;
using volren::test::ScratchDir;
using volren::test::shell_quote;

#if VOLREN_HAVE_NIFTI

constexpr Dims kDims{5, 3, 4};

struct NiftiSpec {
  int datatype = DT_FLOAT32;
  int nifti_type = NIFTI_FTYPE_NIFTI1_1;
  double pixdim[3] = {1, 1, 1};
  int units = NIFTI_UNITS_UNKNOWN;
  double slope = 0.0, inter = 0.0;
  std::int64_t extra_dim = 1;  // dim[4]
};

template <class T>
void fill(void* data, double offset, std::int64_t volumes) {
  T* p = static_cast<T*>(data);
  for (std::int64_t t = 0; t < volumes; ++t)
    for (std::size_t k = 0; k < kDims.z; ++k)
      for (std::size_t j = 0; j < kDims.y; ++j)
        for (std::size_t i = 0; i < kDims.x; ++i) *p++ = static_cast<T>(code(i, j, k) + offset);
}

// Writes kDims of coded values + offset through the library (the type of T must match).
template <class T>
void write_nifti_c(const fs::path& path, const NiftiSpec& spec, double offset = 0.0) {
  const std::int64_t dims[8] = {
      spec.extra_dim > 1 ? 4 : 3, kDims.x, kDims.y, kDims.z, spec.extra_dim, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, spec.datatype, 1);
  ASSERT_NE(nim, nullptr);
  if (spec.datatype != DT_COMPLEX64) fill<T>(nim->data, offset, spec.extra_dim);
  nim->pixdim[1] = nim->dx = spec.pixdim[0];
  nim->pixdim[2] = nim->dy = spec.pixdim[1];
  nim->pixdim[3] = nim->dz = spec.pixdim[2];
  nim->xyz_units = spec.units;
  nim->scl_slope = spec.slope;
  nim->scl_inter = spec.inter;
  if (spec.nifti_type == NIFTI_FTYPE_NIFTI2_1) {
    // libnifti2 3.0.1's nifti_image_write reopens a NIfTI-2 single file for the voxel data and
    // so overwrites the header it just wrote; compose the header with the library and write
    // header, empty extension flag and data with zlib instead.
    nim->nifti_type = NIFTI_FTYPE_NIFTI2_1;
    nifti_2_header h;
    ASSERT_EQ(nifti_convert_nim2n2hdr(nim, &h), 0);
    std::memcpy(h.magic, "n+2\0\r\n\032\n", 8);
    h.vox_offset = 544;
    const bool gz = path.extension() == ".gz";
    gzFile f = gzopen(path.c_str(), gz ? "wb" : "wbT");
    ASSERT_NE(f, nullptr);
    const char no_extensions[4] = {0, 0, 0, 0};
    ASSERT_EQ(gzwrite(f, &h, sizeof h), static_cast<int>(sizeof h));
    ASSERT_EQ(gzwrite(f, no_extensions, 4), 4);
    const auto bytes = static_cast<unsigned>(nim->nvox * nim->nbyper);
    ASSERT_EQ(gzwrite(f, nim->data, bytes), static_cast<int>(bytes));
    ASSERT_EQ(gzclose(f), Z_OK);
  } else {
    ASSERT_EQ(nifti_set_filenames(nim, path.c_str(), 0, 1), 0);
    nim->nifti_type = spec.nifti_type;
    nifti_image_write(nim);
  }
  nifti_image_free(nim);
  ASSERT_TRUE(fs::exists(path)) << path;
}

TEST(FormatsNifti, Nifti1Int16InMillimetres) {
  ScratchDir dir;
  NiftiSpec spec;
  spec.datatype = DT_INT16;
  spec.pixdim[0] = 0.5;
  spec.pixdim[1] = 2.0;
  spec.pixdim[2] = 3.0;
  spec.units = NIFTI_UNITS_MM;
  write_nifti_c<std::int16_t>(dir / "v.nii", spec, -1000);
  const volren::LoadedVolume v = volren::read_nifti(dir / "v.nii");
  expect_coded<float>(v.volume, kDims, -1000);
  EXPECT_EQ(v.stored_type, "int16");
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_NE(v.warnings[0].find("int16"), std::string::npos) << v.warnings[0];
  EXPECT_EQ(v.spacing, (Vec3{500.0f, 2000.0f, 3000.0f}));  // mm -> µm
  EXPECT_TRUE(v.spacing_from_file);
}

TEST(FormatsNifti, Nifti2GzipKeepsUint16) {
  ScratchDir dir;
  NiftiSpec spec;
  spec.datatype = DT_UINT16;
  spec.nifti_type = NIFTI_FTYPE_NIFTI2_1;
  spec.pixdim[0] = 0.25;
  spec.units = NIFTI_UNITS_MICRON;
  write_nifti_c<std::uint16_t>(dir / "v2.nii.gz", spec, 60000);
  // The file really is NIfTI-2 (540-byte header), gzip-compressed.
  int version = 0;
  void* header = nifti_read_header((dir / "v2.nii.gz").c_str(), &version, 1);
  ASSERT_NE(header, nullptr);
  std::free(header);
  EXPECT_EQ(version, 2);
  const std::string bytes = ScratchDir::read(dir / "v2.nii.gz");
  ASSERT_GE(bytes.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[0]), 0x1f);
  EXPECT_EQ(static_cast<unsigned char>(bytes[1]), 0x8b);

  const volren::LoadedVolume v = volren::read_nifti(dir / "v2.nii.gz");
  expect_coded<std::uint16_t>(v.volume, kDims, 60000);
  EXPECT_TRUE(v.warnings.empty());
  EXPECT_EQ(v.spacing, (Vec3{0.25f, 1.0f, 1.0f}));
}

TEST(FormatsNifti, Nifti2UncompressedFloat) {
  ScratchDir dir;
  NiftiSpec spec;
  spec.nifti_type = NIFTI_FTYPE_NIFTI2_1;
  spec.pixdim[2] = 2.5;
  spec.units = NIFTI_UNITS_METER;
  write_nifti_c<float>(dir / "v2.nii", spec, -0.5);
  EXPECT_EQ(fs::file_size(dir / "v2.nii"), 544 + kDims.count() * 4);
  const volren::LoadedVolume v = volren::read_nifti(dir / "v2.nii");
  expect_coded<float>(v.volume, kDims, -0.5);
  EXPECT_TRUE(v.warnings.empty());
  EXPECT_EQ(v.spacing, (Vec3{1e6f, 1e6f, 2.5e6f}));
}

TEST(FormatsNifti, HeaderImagePairKeepsUint8) {
  ScratchDir dir;
  NiftiSpec spec;
  spec.datatype = DT_UINT8;
  spec.nifti_type = NIFTI_FTYPE_NIFTI1_2;
  write_nifti_c<std::uint8_t>(dir / "pair.hdr", spec, 7);
  EXPECT_TRUE(fs::exists(dir / "pair.img"));
  const volren::LoadedVolume v = volren::read_nifti(dir / "pair.hdr");
  expect_coded<std::uint8_t>(v.volume, kDims, 7);
  EXPECT_EQ(v.stored_type, "uint8");
}

TEST(FormatsNifti, ScaleSlopeAndInterceptAreApplied) {
  ScratchDir dir;
  NiftiSpec spec;
  spec.datatype = DT_UINT8;
  spec.slope = 0.5;
  spec.inter = -3.0;
  write_nifti_c<std::uint8_t>(dir / "scaled.nii", spec);
  const volren::LoadedVolume v = volren::read_nifti(dir / "scaled.nii");
  ASSERT_EQ(v.volume.type(), SampleType::float32);
  ASSERT_EQ(v.volume.dims(), kDims);
  const auto data = v.volume.view<float>();
  for (std::size_t k = 0; k < kDims.z; ++k)
    for (std::size_t j = 0; j < kDims.y; ++j)
      for (std::size_t i = 0; i < kDims.x; ++i)
        ASSERT_EQ(data[i + kDims.x * (j + kDims.y * k)], 0.5f * code(i, j, k) - 3.0f);
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_NE(v.warnings[0].find("scl_slope"), std::string::npos) << v.warnings[0];
}

class FormatsNiftiTool : public testing::Test {
 protected:
  void SetUp() override {
    tool_ = volren::test::find_tool({"nifti_tool"});
    if (tool_.empty()) GTEST_SKIP() << "nifti_tool (nifti-bin) is not installed";
  }
  void run(const std::string& args) {
    const auto r = volren::test::run_tool(tool_ + " " + args, dir_ / "tool.log");
    ASSERT_EQ(r.exit_code, 0) << tool_ << " " << args << "\n" << r.output;
  }
  std::string q(const char* name) const { return shell_quote((dir_ / name).string()); }

  std::string tool_;
  ScratchDir dir_;
};

TEST_F(FormatsNiftiTool, CopyToGzipAndHeaderEdit) {
  NiftiSpec spec;
  spec.units = NIFTI_UNITS_MICRON;
  write_nifti_c<float>(dir_ / "src.nii", spec, 0.5);
  run("-copy_im -prefix " + q("copy.nii.gz") + " -infiles " + q("src.nii"));
  const volren::LoadedVolume copy = volren::read_nifti(dir_ / "copy.nii.gz");
  expect_coded<float>(copy.volume, kDims, 0.5);
  EXPECT_TRUE(copy.warnings.empty());

  run("-mod_hdr -mod_field pixdim '1 0.25 0.5 4 1 1 1 1' -prefix " + q("mod.nii") + " -infiles " +
      q("src.nii"));
  const volren::LoadedVolume mod = volren::read_nifti(dir_ / "mod.nii");
  expect_coded<float>(mod.volume, kDims, 0.5);
  EXPECT_EQ(mod.spacing, (Vec3{0.25f, 0.5f, 4.0f}));
}

TEST_F(FormatsNiftiTool, MadeImageOfZeros) {
  run("-make_im -prefix " + q("zeros.nii") + " -new_dim 3 4 5 6 0 0 0 0 -new_datatype 512");
  const volren::LoadedVolume v = volren::read_nifti(dir_ / "zeros.nii");
  ASSERT_EQ(v.volume.dims(), (Dims{4, 5, 6}));
  ASSERT_EQ(v.volume.type(), SampleType::uint16);
  for (std::uint16_t x : v.volume.view<std::uint16_t>()) ASSERT_EQ(x, 0);
}

TEST_F(FormatsNiftiTool, HeaderClaimingFourDimensionsIsRejected) {
  write_nifti_c<float>(dir_ / "src.nii", {});
  run("-mod_hdr -mod_field dim '4 5 3 4 2 1 1 1' -prefix " + q("4d.nii") + " -infiles " +
      q("src.nii"));
  // The header now claims two time points of the data written for one.
  volren::VolumePick pick;
  pick.time = 1;
  expect_error([&] { volren::read_nifti(dir_ / "4d.nii", pick); }, ErrorCategory::io,
               {(dir_ / "4d.nii").string(), "claims 5x3x4x2x1 float32"});
}

// ---- errors --------------------------------------------------------------------------------

TEST(FormatsNifti, MissingGarbageFourDAndComplex) {
  ScratchDir dir;
  expect_error([&] { volren::read_nifti(dir / "none.nii"); }, ErrorCategory::io,
               {(dir / "none.nii").string(), "no such file"});
  const fs::path junk = dir.write("junk.nii", std::string(400, 'x'));
  expect_error([&] { volren::read_nifti(junk); }, ErrorCategory::io,
               {junk.string(), "not a NIfTI"});
  NiftiSpec four;
  four.extra_dim = 2;
  write_nifti_c<float>(dir / "4d.nii", four);
  expect_error([&] { volren::read_nifti(dir / "4d.nii"); }, ErrorCategory::invalid_argument,
               {(dir / "4d.nii").string(), "2 time points", "\"time\": 0..1"});
  volren::VolumePick second;
  second.time = 1;
  expect_coded<float>(volren::read_nifti(dir / "4d.nii", second).volume, kDims);
  NiftiSpec complex;
  complex.datatype = DT_COMPLEX64;
  write_nifti_c<float>(dir / "complex.nii", complex);
  expect_error([&] { volren::read_nifti(dir / "complex.nii"); }, ErrorCategory::unsupported,
               {(dir / "complex.nii").string(), "COMPLEX"});
}

TEST(FormatsNifti, TruncatedFilesAreErrorsNotCrashes) {
  ScratchDir dir;
  write_nifti_c<float>(dir / "cut.nii", {});
  const auto size = fs::file_size(dir / "cut.nii");
  volren::test::truncate_file(dir / "cut.nii", size - 10);
  expect_error([&] { volren::read_nifti(dir / "cut.nii"); }, ErrorCategory::io,
               {(dir / "cut.nii").string(), "truncated", std::to_string(size - 10) + " bytes"});
  volren::test::truncate_file(dir / "cut.nii", 200);  // inside the 348-byte header
  expect_error([&] { volren::read_nifti(dir / "cut.nii"); }, ErrorCategory::io,
               {(dir / "cut.nii").string()});

  write_nifti_c<float>(dir / "cut.nii.gz", {});
  volren::test::truncate_file(dir / "cut.nii.gz", fs::file_size(dir / "cut.nii.gz") - 12);
  expect_error([&] { volren::read_nifti(dir / "cut.nii.gz"); }, ErrorCategory::io,
               {(dir / "cut.nii.gz").string()});

  NiftiSpec pair;
  pair.nifti_type = NIFTI_FTYPE_NIFTI1_2;
  write_nifti_c<float>(dir / "p.hdr", pair);
  fs::remove(dir / "p.img");
  expect_error([&] { volren::read_nifti(dir / "p.hdr"); }, ErrorCategory::io,
               {(dir / "p.hdr").string()});
}

#else

TEST(FormatsNifti, UnavailableBuildsSayWhy) {
  EXPECT_FALSE(volren::have_nifti());
  expect_error([] { volren::read_nifti("x.nii"); }, ErrorCategory::unsupported,
               {"x.nii", "without NIfTI"});
}

#endif

}  // namespace
