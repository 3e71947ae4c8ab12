// TIFF: stacks written by volren and through libtiff directly (tiled, compressed, big-endian,
// other sample types, ImageJ metadata), re-packed by tiffcp, float RGBA images read back with
// libtiff, and every error.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "support/scratch_dir.hpp"
#include "test_formats_common.hpp"
#include "volren/formats.hpp"

#if VOLREN_HAVE_TIFF
#include <tiffio.h>
#endif

namespace {

namespace fs = std::filesystem;
using volren::Dims;
using volren::ErrorCategory;
using volren::SampleType;
using volren::Vec3;
using volren::test::code;
using volren::test::coded_volume;
using volren::test::expect_coded;
using volren::test::expect_error;
using volren::test::ScratchDir;
using volren::test::shell_quote;

#if VOLREN_HAVE_TIFF

constexpr Dims kDims{5, 3, 4};

struct PageSpec {
  std::uint16_t bits = 16;
  std::uint16_t format = SAMPLEFORMAT_UINT;
  std::uint16_t samples = 1;
  std::uint32_t width = kDims.x;
  std::uint32_t height = kDims.y;
};

struct StackSpec {
  const char* mode = "w";  // "wb": big-endian, "w8": BigTIFF
  bool tiled = false;
  std::uint16_t compression = COMPRESSION_NONE;
  float x_res = 0, y_res = 0;  // 0: no resolution tags
  std::uint16_t unit = RESUNIT_NONE;
  std::string description;
};

template <class T>
T page_value(std::size_t i, std::size_t j, std::size_t k, double offset) {
  return static_cast<T>(code(i, j, k) + offset);
}

// Writes pages through libtiff directly: page k, pixel (i, j) holds code(i, j, k) + offset.
template <class T>
void write_stack(const fs::path& path, std::size_t pages, const PageSpec& page,
                 const StackSpec& stack, double offset = 0.0,
                 const std::vector<PageSpec>& per_page = {}) {
  TIFF* t = TIFFOpen(path.c_str(), stack.mode);
  ASSERT_NE(t, nullptr);
  for (std::size_t k = 0; k < pages; ++k) {
    const PageSpec& p = per_page.empty() ? page : per_page[k];
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, p.width);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, p.height);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, p.bits);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, p.samples);
    TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, p.format);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, p.samples == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(t, TIFFTAG_COMPRESSION, stack.compression);
    if (stack.x_res > 0) {
      TIFFSetField(t, TIFFTAG_XRESOLUTION, stack.x_res);
      TIFFSetField(t, TIFFTAG_YRESOLUTION, stack.y_res);
      TIFFSetField(t, TIFFTAG_RESOLUTIONUNIT, stack.unit);
    }
    if (k == 0 && !stack.description.empty()) {
      TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION, stack.description.c_str());
    }
    std::vector<T> pixels(std::size_t{p.width} * p.height * p.samples);
    for (std::size_t j = 0; j < p.height; ++j)
      for (std::size_t i = 0; i < p.width; ++i)
        for (std::size_t s = 0; s < p.samples; ++s)
          pixels[(j * p.width + i) * p.samples + s] = page_value<T>(i, j, k, offset);
    if (stack.tiled) {
      // 16 x 16 tiles (the minimum): one tile holds the whole small page, padded.
      TIFFSetField(t, TIFFTAG_TILEWIDTH, 16u);
      TIFFSetField(t, TIFFTAG_TILELENGTH, 16u);
      std::vector<T> tile(16 * 16 * p.samples);
      for (std::size_t j = 0; j < p.height; ++j)
        std::memcpy(tile.data() + j * 16 * p.samples, pixels.data() + j * p.width * p.samples,
                    p.width * p.samples * sizeof(T));
      ASSERT_GE(TIFFWriteEncodedTile(t, 0, tile.data(), tile.size() * sizeof(T)), 0);
    } else {
      TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 2u);  // several strips, the last one short
      for (std::uint32_t j = 0; j < p.height; ++j) {
        ASSERT_GE(TIFFWriteScanline(t, pixels.data() + j * p.width * p.samples, j, 0), 0);
      }
    }
    ASSERT_TRUE(TIFFWriteDirectory(t));
  }
  TIFFClose(t);
}

TEST(FormatsTiff, OwnStackWriterRoundTripsEachKeptType) {
  ScratchDir dir;
  const Vec3 spacing{0.5f, 0.25f, 2.0f};
  volren::write_tiff_stack(dir / "f.tif", coded_volume<float>(kDims, 0.5), &spacing);
  volren::write_tiff_stack(dir / "u16.tif", coded_volume<std::uint16_t>(kDims, 65000));
  volren::write_tiff_stack(dir / "u8.tif", coded_volume<std::uint8_t>(kDims, 3), &spacing);

  const volren::LoadedVolume f = volren::read_tiff_stack(dir / "f.tif");
  expect_coded<float>(f.volume, kDims, 0.5);
  EXPECT_EQ(f.spacing, spacing);
  EXPECT_TRUE(f.spacing_from_file);
  EXPECT_TRUE(f.warnings.empty());
  EXPECT_EQ(f.stored_type, "float32");

  const volren::LoadedVolume u16 = volren::read_tiff_stack(dir / "u16.tif");
  expect_coded<std::uint16_t>(u16.volume, kDims, 65000);
  EXPECT_EQ(u16.spacing, (Vec3{1, 1, 1}));
  EXPECT_FALSE(u16.spacing_from_file);

  const volren::LoadedVolume u8 = volren::read_tiff_stack(dir / "u8.tif");
  expect_coded<std::uint8_t>(u8.volume, kDims, 3);
  EXPECT_EQ(u8.spacing, spacing);
}

TEST(FormatsTiff, OwnStackWriterLayoutCheckedWithLibtiff) {
  ScratchDir dir;
  const Vec3 spacing{0.5f, 0.25f, 2.0f};
  volren::write_tiff_stack(dir / "s.tif", coded_volume<std::uint16_t>(kDims), &spacing);
  TIFF* t = TIFFOpen((dir / "s.tif").c_str(), "r");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(TIFFNumberOfDirectories(t), kDims.z);
  std::uint32_t w = 0, h = 0;
  std::uint16_t bits = 0;
  float xres = 0, yres = 0;
  char* description = nullptr;
  TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(t, TIFFTAG_IMAGELENGTH, &h);
  TIFFGetField(t, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetField(t, TIFFTAG_XRESOLUTION, &xres);
  TIFFGetField(t, TIFFTAG_YRESOLUTION, &yres);
  ASSERT_TRUE(TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &description));
  EXPECT_EQ(w, kDims.x);
  EXPECT_EQ(h, kDims.y);
  EXPECT_EQ(bits, 16);
  EXPECT_EQ(xres, 2.0f);  // pixels per unit = 1 / spacing
  EXPECT_EQ(yres, 4.0f);
  EXPECT_NE(std::string(description).find("spacing=2\n"), std::string::npos) << description;
  ASSERT_TRUE(TIFFSetDirectory(t, 3));
  std::vector<std::uint16_t> row(kDims.x);
  ASSERT_EQ(TIFFReadScanline(t, row.data(), 2, 0), 1);
  for (std::size_t i = 0; i < kDims.x; ++i) EXPECT_EQ(row[i], code(i, 2, 3));
  TIFFClose(t);
}

TEST(FormatsTiff, ReadsTiledCompressedBigEndianStacksWithUnits) {
  ScratchDir dir;
  // 4 pixels per cm and ImageJ's spacing 0.5 (cm): 2500 µm in x, y and 5000 µm in z.
  StackSpec stack;
  stack.mode = "wb";
  stack.tiled = true;
  stack.compression = COMPRESSION_ADOBE_DEFLATE;
  stack.x_res = 4.0f;
  stack.y_res = 4.0f;
  stack.unit = RESUNIT_CENTIMETER;
  stack.description = "ImageJ=1.53t\nimages=4\nslices=4\nunit=cm\nspacing=0.5\nloop=false\n";
  write_stack<std::uint16_t>(dir / "tiled.tif", kDims.z, {}, stack, 40000);
  const volren::LoadedVolume v = volren::read_tiff_stack(dir / "tiled.tif");
  expect_coded<std::uint16_t>(v.volume, kDims, 40000);
  EXPECT_FLOAT_EQ(v.spacing.x, 2500.0f);
  EXPECT_FLOAT_EQ(v.spacing.y, 2500.0f);
  EXPECT_FLOAT_EQ(v.spacing.z, 5000.0f);

  // LZW strips, unit "none" with ImageJ micron: spacing numbers as written; no z: z = x.
  StackSpec lzw;
  lzw.compression = COMPRESSION_LZW;
  lzw.x_res = 2.0f;
  lzw.y_res = 0.5f;
  write_stack<std::uint8_t>(dir / "lzw.tif", kDims.z, {8}, lzw, 1);
  const volren::LoadedVolume u = volren::read_tiff_stack(dir / "lzw.tif");
  expect_coded<std::uint8_t>(u.volume, kDims, 1);
  EXPECT_EQ(u.spacing, (Vec3{0.5f, 2.0f, 0.5f}));
}

TEST(FormatsTiff, OtherSampleTypesConvertToFloatWithWarning) {
  ScratchDir dir;
  write_stack<std::uint32_t>(dir / "u32.tif", kDims.z, {32, SAMPLEFORMAT_UINT}, {}, 100000);
  write_stack<std::int16_t>(dir / "s16.tif", kDims.z, {16, SAMPLEFORMAT_INT}, {}, -500);
  write_stack<double>(dir / "f64.tif", kDims.z, {64, SAMPLEFORMAT_IEEEFP}, {}, 0.125);
  write_stack<std::int8_t>(dir / "s8.tif", kDims.z, {8, SAMPLEFORMAT_INT}, {}, -100);
  const struct {
    const char* file;
    const char* type;
    double offset;
  } cases[] = {{"u32.tif", "uint32", 100000},
               {"s16.tif", "int16", -500},
               {"f64.tif", "float64", 0.125},
               {"s8.tif", "int8", -100}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const volren::LoadedVolume v = volren::read_tiff_stack(dir / c.file);
    expect_coded<float>(v.volume, kDims, c.offset);
    EXPECT_EQ(v.stored_type, c.type);
    ASSERT_EQ(v.warnings.size(), 1u);
    EXPECT_NE(v.warnings[0].find(c.type), std::string::npos) << v.warnings[0];
    EXPECT_NE(v.warnings[0].find(c.file), std::string::npos) << v.warnings[0];
  }
}

TEST(FormatsTiff, TiffcpRepackedStackReadsTheSame) {
  const std::string tiffcp = volren::test::find_tool({"tiffcp"});
  if (tiffcp.empty()) GTEST_SKIP() << "tiffcp (libtiff-tools) is not installed";
  ScratchDir dir;
  const Vec3 spacing{0.5f, 0.25f, 2.0f};
  volren::write_tiff_stack(dir / "in.tif", coded_volume<float>(kDims, -3.5), &spacing);
  // Big-endian, deflate-compressed, tiled: everything our writer does not do.
  const auto r = volren::test::run_tool(tiffcp + " -B -c zip -t -w 16 -l 16 " +
                                            shell_quote((dir / "in.tif").string()) + " " +
                                            shell_quote((dir / "out.tif").string()),
                                        dir / "log.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  TIFF* t = TIFFOpen((dir / "out.tif").c_str(), "r");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(TIFFIsTiled(t));
  EXPECT_TRUE(TIFFIsBigEndian(t));
  TIFFClose(t);
  const volren::LoadedVolume v = volren::read_tiff_stack(dir / "out.tif");
  expect_coded<float>(v.volume, kDims, -3.5);
  EXPECT_EQ(v.spacing, spacing);

  // tiffcp also concatenates files into one stack: two single-page files become two pages.
  volren::write_tiff_stack(dir / "a.tif", coded_volume<std::uint8_t>({5, 3, 1}));
  volren::write_tiff_stack(dir / "b.tif", coded_volume<std::uint8_t>({5, 3, 1}, 100));
  const auto r2 = volren::test::run_tool(tiffcp + " " + shell_quote((dir / "a.tif").string()) +
                                             " " + shell_quote((dir / "b.tif").string()) + " " +
                                             shell_quote((dir / "ab.tif").string()),
                                         dir / "log2.txt");
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const volren::LoadedVolume ab = volren::read_tiff_stack(dir / "ab.tif");
  ASSERT_EQ(ab.volume.dims(), (Dims{5, 3, 2}));
  // Page 0 keeps a.tif's ImageJ description, which counts one image.
  ASSERT_EQ(ab.warnings.size(), 1u);
  EXPECT_NE(ab.warnings[0].find("images=1 but the file has 2 pages"), std::string::npos);
  const auto data = ab.volume.view<std::uint8_t>();
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(data[i + 5 * j], code(i, j, 0));
      EXPECT_EQ(data[i + 5 * j + 15], code(i, j, 0) + 100);
    }
}

TEST(FormatsTiff, FloatRgbaImageReadBackWithLibtiff) {
  ScratchDir dir;
  volren::Image img(3, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      for (int c = 0; c < 4; ++c) img.pixel(x, y)[c] = 100.0f * y + 10.0f * x + c + 0.25f;
  volren::write_tiff_float(dir / "img.tif", img);
  TIFF* t = TIFFOpen((dir / "img.tif").c_str(), "r");
  ASSERT_NE(t, nullptr);
  std::uint16_t bits = 0, samples = 0, format = 0, extra_count = 0, photometric = 0;
  std::uint16_t* extra = nullptr;
  TIFFGetField(t, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetField(t, TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetField(t, TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetField(t, TIFFTAG_PHOTOMETRIC, &photometric);
  ASSERT_TRUE(TIFFGetField(t, TIFFTAG_EXTRASAMPLES, &extra_count, &extra));
  EXPECT_EQ(bits, 32);
  EXPECT_EQ(samples, 4);
  EXPECT_EQ(format, SAMPLEFORMAT_IEEEFP);
  EXPECT_EQ(photometric, PHOTOMETRIC_RGB);
  ASSERT_EQ(extra_count, 1);
  EXPECT_EQ(extra[0], EXTRASAMPLE_ASSOCALPHA);  // premultiplied colours
  std::vector<float> row(12);
  for (std::uint32_t y = 0; y < 2; ++y) {
    ASSERT_EQ(TIFFReadScanline(t, row.data(), y, 0), 1);
    for (int x = 0; x < 3; ++x)
      for (int c = 0; c < 4; ++c) EXPECT_EQ(row[x * 4 + c], 100.0f * y + 10.0f * x + c + 0.25f);
  }
  TIFFClose(t);

  expect_error([&] { volren::write_tiff_float(dir / "bad.tif", volren::Image()); },
               ErrorCategory::invalid_argument, {(dir / "bad.tif").string()});
  EXPECT_FALSE(fs::exists(dir / "bad.tif"));
}

// ---- errors --------------------------------------------------------------------------------

TEST(FormatsTiff, MissingAndNotTiff) {
  ScratchDir dir;
  expect_error([&] { volren::read_tiff_stack(dir / "none.tif"); }, ErrorCategory::io,
               {(dir / "none.tif").string(), "no such file"});
  const fs::path junk = dir.write("junk.tif", "definitely not a TIFF file");
  expect_error([&] { volren::read_tiff_stack(junk); }, ErrorCategory::io,
               {junk.string(), "cannot open as TIFF"});
}

TEST(FormatsTiff, PagesMustMatch) {
  ScratchDir dir;
  PageSpec small;
  small.width = 4;
  write_stack<std::uint16_t>(dir / "sizes.tif", 3, {}, {}, 0, {PageSpec{}, PageSpec{}, small});
  expect_error([&] { volren::read_tiff_stack(dir / "sizes.tif"); }, ErrorCategory::invalid_argument,
               {(dir / "sizes.tif").string(), "page 2 is 4x3", "page 0 is 5x3"});
  write_stack<std::uint16_t>(dir / "types.tif", 2, {}, {}, 0,
                             {PageSpec{}, PageSpec{16, SAMPLEFORMAT_INT}});
  expect_error([&] { volren::read_tiff_stack(dir / "types.tif"); }, ErrorCategory::invalid_argument,
               {"page 1", "int16", "uint16"});
}

TEST(FormatsTiff, UnsupportedPagesAndUnpickedHyperstacks) {
  ScratchDir dir;
  // Files of several volumes need a pick (test_formats_picks.cpp reads each one).
  write_stack<std::uint8_t>(dir / "rgb.tif", 1, {8, SAMPLEFORMAT_UINT, 3}, {});
  expect_error([&] { volren::read_tiff_stack(dir / "rgb.tif"); }, ErrorCategory::invalid_argument,
               {(dir / "rgb.tif").string(), "3 samples per pixel", "\"channel\": 0..2"});
  StackSpec hyper;
  hyper.description = "ImageJ=1.53t\nimages=4\nchannels=2\nslices=2\nhyperstack=true\n";
  write_stack<std::uint8_t>(dir / "hyper.tif", 4, {8}, hyper);
  expect_error([&] { volren::read_tiff_stack(dir / "hyper.tif"); }, ErrorCategory::invalid_argument,
               {(dir / "hyper.tif").string(), "2 channels", "\"channel\": 0..1"});
  StackSpec odd;
  odd.description = "ImageJ=1.53t\nimages=4\nchannels=2\nslices=3\nhyperstack=true\n";
  write_stack<std::uint8_t>(dir / "odd.tif", 4, {8}, odd);
  expect_error([&] { volren::read_tiff_stack(dir / "odd.tif"); }, ErrorCategory::invalid_argument,
               {"channels=2, slices=3, frames=1 (6 images) but images=4"});
  StackSpec big;
  big.description = "ImageJ=1.53t\nimages=400\nslices=400\n";
  write_stack<std::uint8_t>(dir / "imagej_big.tif", 1, {8}, big);
  expect_error([&] { volren::read_tiff_stack(dir / "imagej_big.tif"); }, ErrorCategory::unsupported,
               {"images=400", "1 pages"});
  // 1-bit pages.
  TIFF* t = TIFFOpen((dir / "bits.tif").c_str(), "w");
  ASSERT_NE(t, nullptr);
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, 8u);
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, 2u);
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 1);
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  unsigned char bits_row[1] = {0xA5};
  TIFFWriteScanline(t, bits_row, 0, 0);
  TIFFWriteScanline(t, bits_row, 1, 0);
  TIFFClose(t);
  expect_error([&] { volren::read_tiff_stack(dir / "bits.tif"); }, ErrorCategory::unsupported,
               {(dir / "bits.tif").string(), "uint1"});
}

TEST(FormatsTiff, TruncatedStackIsAnErrorNotACrash) {
  ScratchDir dir;
  const fs::path p = dir / "cut.tif";
  // Classic TIFF written by libtiff puts each directory after its page's data, so cutting the
  // file loses data of the last page or the directory chain itself.
  volren::write_tiff_stack(p, coded_volume<float>({40, 30, 6}));
  const auto size = fs::file_size(p);
  for (std::uintmax_t keep : {size - 300, size - 5000, size / 2, std::uintmax_t{8}}) {
    SCOPED_TRACE(keep);
    fs::copy_file(p, dir / "short.tif", fs::copy_options::overwrite_existing);
    volren::test::truncate_file(dir / "short.tif", keep);
    expect_error([&] { volren::read_tiff_stack(dir / "short.tif"); }, ErrorCategory::io,
                 {(dir / "short.tif").string()});
  }
}

TEST(FormatsTiff, FailedWriteLeavesNothing) {
  ScratchDir dir;
  const Vec3 bad{1.0f, -1.0f, 1.0f};
  expect_error([&] { volren::write_tiff_stack(dir / "s.tif", coded_volume<float>(kDims), &bad); },
               ErrorCategory::invalid_argument, {(dir / "s.tif").string(), "spacing"});
  EXPECT_TRUE(volren::test::file_names(dir.path()).empty());
}

#else

TEST(FormatsTiff, UnavailableBuildsSayWhy) {
  EXPECT_FALSE(volren::have_tiff());
  expect_error([] { volren::read_tiff_stack("x.tif"); }, ErrorCategory::unsupported,
               {"x.tif", "without TIFF"});
}

#endif

}  // namespace
