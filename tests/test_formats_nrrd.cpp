// NRRD: volren's writer checked through teem's C API, files made by teem's `unu` (raw and gzip,
// big-endian, detached headers, space directions with units, other types) read back, errors.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "support/scratch_dir.hpp"
#include "test_formats_common.hpp"
#include "volren/formats.hpp"

#if VOLREN_HAVE_NRRD
#include <teem/nrrd.h>
#endif

namespace {

namespace fs = std::filesystem;
using volren::Dims;
using volren::ErrorCategory;
using volren::Vec3;
using volren::test::code;
using volren::test::coded_volume;
using volren::test::expect_coded;
using volren::test::expect_error;
using volren::test::ScratchDir;
using volren::test::shell_quote;

#if VOLREN_HAVE_NRRD

constexpr Dims kDims{5, 3, 4};

// Coded samples (x fastest) as raw bytes in the given byte order.
template <class T>
fs::path write_raw_samples(const fs::path& p, double offset, bool big_endian) {
  std::ofstream out(p, std::ios::binary);
  for (std::size_t k = 0; k < kDims.z; ++k)
    for (std::size_t j = 0; j < kDims.y; ++j)
      for (std::size_t i = 0; i < kDims.x; ++i) {
        const T v = static_cast<T>(code(i, j, k) + offset);
        unsigned char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        if (big_endian == (std::endian::native == std::endian::little)) {
          for (std::size_t a = 0; a < sizeof(T) / 2; ++a) std::swap(b[a], b[sizeof(T) - 1 - a]);
        }
        out.write(reinterpret_cast<const char*>(b), sizeof(T));
      }
  return p;
}

class FormatsNrrdUnu : public testing::Test {
 protected:
  void SetUp() override {
    unu_ = volren::test::find_tool({"teem-unu", "unu"});
    if (unu_.empty()) GTEST_SKIP() << "teem's unu (teem-apps) is not installed";
  }
  void unu(const std::string& args) {
    const auto r = volren::test::run_tool(unu_ + " " + args, dir_ / "unu.log");
    ASSERT_EQ(r.exit_code, 0) << unu_ << " " << args << "\n" << r.output;
  }
  std::string q(const char* name) const { return shell_quote((dir_ / name).string()); }

  std::string unu_;
  ScratchDir dir_;
};

TEST(FormatsNrrd, OwnWriterRoundTripsRawAndGzip) {
  ScratchDir dir;
  const Vec3 spacing{0.5f, 2.0f, 3.0f};
  volren::write_nrrd(dir / "f.nrrd", coded_volume<float>(kDims, 0.5), &spacing);
  volren::write_nrrd(dir / "u16.nrrd", coded_volume<std::uint16_t>(kDims, 60000), nullptr, true);
  volren::write_nrrd(dir / "u8.nrrd", coded_volume<std::uint8_t>(kDims, 9), &spacing, true);
  const volren::LoadedVolume f = volren::read_nrrd(dir / "f.nrrd");
  expect_coded<float>(f.volume, kDims, 0.5);
  EXPECT_EQ(f.spacing, spacing);
  EXPECT_TRUE(f.spacing_from_file);
  EXPECT_TRUE(f.warnings.empty());
  const volren::LoadedVolume u16 = volren::read_nrrd(dir / "u16.nrrd");
  expect_coded<std::uint16_t>(u16.volume, kDims, 60000);
  EXPECT_EQ(u16.spacing, (Vec3{1, 1, 1}));
  EXPECT_FALSE(u16.spacing_from_file);
  expect_coded<std::uint8_t>(volren::read_nrrd(dir / "u8.nrrd").volume, kDims, 9);
  EXPECT_EQ(volren::test::file_names(dir.path()).size(), 3u);
}

TEST(FormatsNrrd, OwnWriterCheckedThroughTeemCApi) {
  ScratchDir dir;
  const Vec3 spacing{0.5f, 2.0f, 3.0f};
  volren::write_nrrd(dir / "v.nrrd", coded_volume<std::uint16_t>(kDims), &spacing, true);
  Nrrd* n = nrrdNew();
  ASSERT_EQ(nrrdLoad(n, (dir / "v.nrrd").c_str(), nullptr), 0);
  EXPECT_EQ(n->dim, 3u);
  EXPECT_EQ(n->type, nrrdTypeUShort);
  EXPECT_EQ(n->axis[0].size, kDims.x);
  EXPECT_EQ(n->axis[1].size, kDims.y);
  EXPECT_EQ(n->axis[2].size, kDims.z);
  EXPECT_EQ(n->axis[0].spacing, 0.5);
  EXPECT_EQ(n->axis[2].spacing, 3.0);
  const auto* data = static_cast<const std::uint16_t*>(n->data);
  EXPECT_EQ(data[3 + 5 * (2 + 3 * 1)], code(3, 2, 1));
  nrrdNuke(n);
  // The header says what the writer chose.
  const std::string bytes = ScratchDir::read(dir / "v.nrrd");
  EXPECT_NE(bytes.find("encoding: gzip"), std::string::npos);
  EXPECT_NE(bytes.find("sizes: 5 3 4"), std::string::npos);
}

TEST_F(FormatsNrrdUnu, MakeAndSaveBigEndianGzipInt16) {
  write_raw_samples<std::int16_t>(dir_ / "data.raw", -300, true);
  unu("make -i " + q("data.raw") + " -t short -s 5 3 4 -sp 0.5 2 3 -en big -o " + q("mk.nrrd"));
  unu("save -i " + q("mk.nrrd") + " -f nrrd -e gzip -en big -o " + q("gz.nrrd"));
  for (const char* name : {"mk.nrrd", "gz.nrrd"}) {
    SCOPED_TRACE(name);
    const volren::LoadedVolume v = volren::read_nrrd(dir_ / name);
    expect_coded<float>(v.volume, kDims, -300);
    EXPECT_EQ(v.stored_type, "int16");
    ASSERT_EQ(v.warnings.size(), 1u);
    EXPECT_NE(v.warnings[0].find("int16"), std::string::npos) << v.warnings[0];
    EXPECT_EQ(v.spacing, (Vec3{0.5f, 2.0f, 3.0f}));
  }
}

TEST_F(FormatsNrrdUnu, DetachedHeaderKeepsUint16) {
  write_raw_samples<std::uint16_t>(dir_ / "data.raw", 50000, false);
  // unu writes "data file: ./" + the -i name, so give it a relative one.
  const auto r = volren::test::run_tool("cd " + shell_quote(dir_.path().string()) + " && " + unu_ +
                                            " make -h -i data.raw -t ushort -s 5 3 4 -en little "
                                            "-o v.nhdr",
                                        dir_ / "unu.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(ScratchDir::read(dir_ / "v.nhdr").find("data file: ./data.raw"), std::string::npos);
  const volren::LoadedVolume v = volren::read_nrrd(dir_ / "v.nhdr");
  expect_coded<std::uint16_t>(v.volume, kDims, 50000);
  EXPECT_TRUE(v.warnings.empty());
}

TEST_F(FormatsNrrdUnu, SpaceDirectionsWithUnitsGiveMicrometres) {
  write_raw_samples<float>(dir_ / "data.raw", 0.25, false);
  unu("make -i " + q("data.raw") +
      " -t float -s 5 3 4 -spc RAS -dirs '(0.5,0,0) (0,-2,0) (0,0,3)' -spu mm mm mm -o " +
      q("dirs.nrrd"));
  const volren::LoadedVolume v = volren::read_nrrd(dir_ / "dirs.nrrd");
  expect_coded<float>(v.volume, kDims, 0.25);
  EXPECT_FLOAT_EQ(v.spacing.x, 500.0f);
  EXPECT_FLOAT_EQ(v.spacing.y, 2000.0f);
  EXPECT_FLOAT_EQ(v.spacing.z, 3000.0f);
}

TEST_F(FormatsNrrdUnu, ConvertedOwnFileReadsAsFloat) {
  const Vec3 spacing{1.5f, 1.0f, 0.5f};
  volren::write_nrrd(dir_ / "u8.nrrd", coded_volume<std::uint8_t>(kDims, 100), &spacing);
  unu("convert -i " + q("u8.nrrd") + " -t double -o " + q("f64.nrrd"));
  const volren::LoadedVolume v = volren::read_nrrd(dir_ / "f64.nrrd");
  expect_coded<float>(v.volume, kDims, 100);
  EXPECT_EQ(v.stored_type, "float64");
  EXPECT_EQ(v.spacing, spacing);
}

TEST_F(FormatsNrrdUnu, FourAxesAreRejected) {
  std::vector<float> zeros(2 * kDims.count());
  std::ofstream(dir_ / "data.raw", std::ios::binary)
      .write(reinterpret_cast<const char*>(zeros.data()),
             static_cast<std::streamsize>(zeros.size() * sizeof(float)));
  unu("make -i " + q("data.raw") + " -t float -s 5 3 4 2 -o " + q("4d.nrrd"));
  expect_error([&] { volren::read_nrrd(dir_ / "4d.nrrd"); }, ErrorCategory::unsupported,
               {(dir_ / "4d.nrrd").string(), "5 3 4 2", "at most 3"});
}

// ---- errors --------------------------------------------------------------------------------

TEST(FormatsNrrd, MissingGarbageAndTruncated) {
  ScratchDir dir;
  expect_error([&] { volren::read_nrrd(dir / "none.nrrd"); }, ErrorCategory::io,
               {(dir / "none.nrrd").string(), "no such file"});
  const fs::path junk = dir.write("junk.nrrd", "NRRD0004\ntype: banana\n\n");
  expect_error([&] { volren::read_nrrd(junk); }, ErrorCategory::io,
               {junk.string(), "cannot read as NRRD"});
  volren::write_nrrd(dir / "cut.nrrd", coded_volume<float>(kDims));
  volren::test::truncate_file(dir / "cut.nrrd", fs::file_size(dir / "cut.nrrd") - 7);
  expect_error([&] { volren::read_nrrd(dir / "cut.nrrd"); }, ErrorCategory::io,
               {(dir / "cut.nrrd").string()});
  // A detached header whose data file is missing.
  const fs::path lonely = dir.write("lonely.nhdr",
                                    "NRRD0004\ntype: float\ndimension: 3\nsizes: 5 3 4\n"
                                    "endian: little\nencoding: raw\ndata file: gone.raw\n");
  expect_error([&] { volren::read_nrrd(lonely); }, ErrorCategory::io, {lonely.string()});
}

TEST(FormatsNrrd, WriterRejectsDetachedNamesAndBadSpacing) {
  ScratchDir dir;
  expect_error([&] { volren::write_nrrd(dir / "v.nhdr", coded_volume<float>(kDims)); },
               ErrorCategory::unsupported, {(dir / "v.nhdr").string(), ".nrrd"});
  const Vec3 bad{0.0f, 1.0f, 1.0f};
  expect_error([&] { volren::write_nrrd(dir / "v.nrrd", coded_volume<float>(kDims), &bad); },
               ErrorCategory::invalid_argument, {"spacing"});
  EXPECT_TRUE(volren::test::file_names(dir.path()).empty());
}

#else

TEST(FormatsNrrd, UnavailableBuildsSayWhy) {
  EXPECT_FALSE(volren::have_nrrd());
  expect_error([] { volren::read_nrrd("x.nrrd"); }, ErrorCategory::unsupported,
               {"x.nrrd", "without NRRD"});
}

#endif

}  // namespace
