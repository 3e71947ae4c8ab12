// File formats: NPY bytes parsed by hand, PNG read back with libpng, raw volumes in both byte
// orders, error messages that name the file, and writes that never clobber a good file.
#include <gtest/gtest.h>
#include <png.h>
#include <sys/resource.h>

#include <bit>
#include <cmath>
#include <csetjmp>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/io.hpp"

namespace {

namespace fs = std::filesystem;
using volren::Dims;
using volren::Error;
using volren::ErrorCategory;
using volren::Image;
using volren::SampleType;
using volren::Volume;
using volren::test::ScratchDir;

// Pixel (x, y), channel c gets a value that encodes where it is, so any reordering shows.
float code(int x, int y, int c) { return 100.0f * y + 10.0f * x + c + 0.5f; }

Image coded_image(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c) img.pixel(x, y)[c] = code(x, y, c);
  return img;
}

float le_float(const std::string& bytes, std::size_t at) {
  std::uint32_t u = 0;
  for (int b = 3; b >= 0; --b) u = (u << 8) | static_cast<unsigned char>(bytes[at + b]);
  return std::bit_cast<float>(u);
}

std::vector<fs::path> entries(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename());
  return out;
}

// Expects `f` to throw volren::Error of `category` whose message contains every one of `parts`.
template <class F>
void expect_error(F&& f, ErrorCategory category, std::vector<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected volren::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), category) << e.what();
    for (const std::string& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "\"" << e.what() << "\" lacks \"" << p << "\"";
    }
  }
}

// ---- NPY --------------------------------------------------------------------------------------

TEST(IoNpy, HeaderAndDataBytes) {
  ScratchDir dir;
  const int w = 3, h = 2;
  volren::write_npy(dir / "img.npy", coded_image(w, h));
  const std::string bytes = ScratchDir::read(dir / "img.npy");

  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 6), std::string("\x93NUMPY", 6));
  EXPECT_EQ(bytes[6], '\x01');  // version 1.0
  EXPECT_EQ(bytes[7], '\x00');
  const std::size_t header_len =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  const std::size_t data_at = 10 + header_len;
  EXPECT_EQ(data_at % 16, 0u) << "NPY requires 16-byte alignment of the data";
  const std::string header = bytes.substr(10, header_len);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos) << header;
  EXPECT_NE(header.find("'fortran_order': False"), std::string::npos) << header;
  EXPECT_NE(header.find("'shape': (2, 3, 4)"), std::string::npos) << header;  // (H, W, 4)

  ASSERT_EQ(bytes.size(), data_at + static_cast<std::size_t>(w * h * 4) * 4);
  // C order of shape (H, W, 4): index ((y * W) + x) * 4 + c, row 0 first.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c) {
        const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 4 + c;
        EXPECT_EQ(le_float(bytes, data_at + 4 * i), code(x, y, c)) << x << "," << y << "," << c;
      }
}

TEST(IoNpy, RoundTrip) {
  ScratchDir dir;
  const Image img = coded_image(5, 4);
  volren::write_npy(dir / "a.npy", img);
  const Image back = volren::read_npy(dir / "a.npy");
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 4);
  EXPECT_EQ(back.rgba, img.rgba);
  EXPECT_EQ(entries(dir.path()).size(), 1u) << "no temporary file left behind";
}

// An NPY v1.0 file with the given header dict and `data_bytes` zero bytes of data.
std::string npy_with(const std::string& dict, std::size_t data_bytes) {
  std::string header = dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  return out + header + std::string(data_bytes, '\0');
}

TEST(IoNpy, ReadRejectsOtherLayouts) {
  ScratchDir dir;
  // The hand-made file is accepted when it is what write_npy would write.
  const auto good = dir.write(
      "good.npy",
      npy_with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 1, 4), }", 2 * 1 * 4 * 4));
  EXPECT_EQ(volren::read_npy(good).width, 1);

  const struct {
    const char* name;
    std::string bytes;
    const char* says;
  } cases[] = {
      {"f8.npy", npy_with("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 1, 4), }", 64),
       "<f8"},
      {"be.npy", npy_with("{'descr': '>f4', 'fortran_order': False, 'shape': (2, 1, 4), }", 32),
       ">f4"},
      {"rgb.npy", npy_with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 1, 3), }", 24),
       "expected 4"},
      {"2d.npy", npy_with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 4), }", 32),
       "(H, W, 4)"},
      {"fortran.npy", npy_with("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 1, 4), }", 32),
       "Fortran"},
      {"short.npy", npy_with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 1, 4), }", 31),
       "31"},
      {"magic.npy", std::string("PK\x03\x04 not an npy file at all"), "magic"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const auto p = dir.write(c.name, c.bytes);
    expect_error([&] { volren::read_npy(p); }, ErrorCategory::io, {p.string(), c.says});
  }
  expect_error([&] { volren::read_npy(dir / "missing.npy"); }, ErrorCategory::io,
               {(dir / "missing.npy").string()});
}

// ---- PNG --------------------------------------------------------------------------------------

struct DecodedPng {
  int width = 0, height = 0, bit_depth = 0, color_type = -1;
  std::vector<std::vector<unsigned char>> rows;
};

bool decode_png(const fs::path& path, DecodedPng& out) {
  std::FILE* f = std::fopen(path.string().c_str(), "rb");
  if (f == nullptr) return false;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return false;
  }
  png_init_io(png, f);
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  out.width = static_cast<int>(png_get_image_width(png, info));
  out.height = static_cast<int>(png_get_image_height(png, info));
  out.bit_depth = png_get_bit_depth(png, info);
  out.color_type = png_get_color_type(png, info);
  png_bytepp rows = png_get_rows(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  for (int y = 0; y < out.height; ++y) out.rows.emplace_back(rows[y], rows[y] + row_bytes);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return true;
}

TEST(IoPng, EightBitMatchesNormalizedImage) {
  ScratchDir dir;
  // Non-negative colours, max 8 (alpha 20 must not take part): normalized value = v / 8.
  const int w = 4, h = 3;
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = img.pixel(x, y);
      p[0] = 0.5f * x;      // 0 .. 1.5
      p[1] = 2.0f * y + x;  // 0 .. 7
      p[2] = (x == 3 && y == 2) ? 8.0f : 0.1f * (x + y);
      p[3] = 20.0f;
    }
  volren::write_png(dir / "img.png", img);
  DecodedPng png;
  ASSERT_TRUE(decode_png(dir / "img.png", png));
  EXPECT_EQ(png.width, w);
  EXPECT_EQ(png.height, h);
  EXPECT_EQ(png.bit_depth, 8);
  EXPECT_EQ(png.color_type, PNG_COLOR_TYPE_RGB);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const double expected = img.pixel(x, y)[c] / 8.0;
        const double got = png.rows[y][3 * x + c] / 255.0;
        EXPECT_NEAR(got, expected, 1.0 / 255.0) << x << "," << y << "," << c;
      }
}

TEST(IoPng, SixteenBitWithNegativeValues) {
  ScratchDir dir;
  // m = -1, M = 3: normalized (v + 1) / 4.
  Image img(2, 1);
  const float values[8] = {-1.0f, 0.0f, 1.0f, 1.0f, 3.0f, 2.0f, -0.5f, 1.0f};
  std::copy(values, values + 8, img.rgba.begin());
  volren::write_png(dir / "img16.png", img, 16);
  DecodedPng png;
  ASSERT_TRUE(decode_png(dir / "img16.png", png));
  EXPECT_EQ(png.bit_depth, 16);
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 3; ++c) {
      const auto* s = &png.rows[0][(3 * x + c) * 2];
      const double got = ((s[0] << 8) | s[1]) / 65535.0;  // PNG samples are big endian
      EXPECT_NEAR(got, (values[4 * x + c] + 1.0) / 4.0, 1.0 / 65535.0) << x << "," << c;
    }
}

TEST(IoPng, RejectsBadBitDepth) {
  ScratchDir dir;
  expect_error([&] { volren::write_png(dir / "x.png", Image(2, 2), 12); },
               ErrorCategory::invalid_argument, {"bit_depth", "12"});
  EXPECT_TRUE(entries(dir.path()).empty());
}

// ---- raw volumes ------------------------------------------------------------------------------

template <class T>
void raw_round_trip(std::vector<T> data, double scale) {
  ScratchDir dir;
  const Dims dims{3, 2, 2};
  const Volume v = Volume::from_vector<T>(dims, data);
  volren::write_raw(dir / "v.raw", v);
  const std::string bytes = ScratchDir::read(dir / "v.raw");
  ASSERT_EQ(bytes.size(), data.size() * sizeof(T));
  // Little endian in the file, x fastest: sample i at bytes [i*sizeof(T), ...).
  for (std::size_t i = 0; i < data.size(); ++i) {
    std::uint64_t u = 0;
    for (int b = sizeof(T) - 1; b >= 0; --b) {
      u = (u << 8) | static_cast<unsigned char>(bytes[i * sizeof(T) + b]);
    }
    T decoded;
    if constexpr (sizeof(T) == 4) {
      decoded = std::bit_cast<T>(static_cast<std::uint32_t>(u));
    } else {
      decoded = static_cast<T>(u);
    }
    EXPECT_EQ(decoded, data[i]) << i;
  }
  const Volume back = volren::read_raw(dir / "v.raw", dims, volren::sample_type_of<T>());
  EXPECT_EQ(back.dims(), dims);
  EXPECT_EQ(back.type(), volren::sample_type_of<T>());
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t j = 0; j < 2; ++j)
      for (std::size_t i = 0; i < 3; ++i) {
        const T raw = data[i + 3 * (j + 2 * k)];
        EXPECT_FLOAT_EQ(back.at(i, j, k), static_cast<float>(raw / scale));
      }
}

TEST(IoRaw, RoundTripUint8) {
  // Every type samples in its stored units (SPEC §1): Volume::at gives the integers back.
  raw_round_trip<std::uint8_t>({0, 1, 2, 3, 50, 100, 128, 200, 250, 251, 254, 255}, 1.0);
}

TEST(IoRaw, RoundTripUint16) {
  raw_round_trip<std::uint16_t>({0, 1, 258, 4096, 30000, 40000, 65535, 7, 9, 11, 13, 0x8001}, 1.0);
}

TEST(IoRaw, RoundTripFloat32) {
  raw_round_trip<float>(
      {-1.5f, 0.0f, 1e-8f, 3.25f, 1e6f, -7.0f, 0.1f, 0.2f, 0.3f, 2.0f, 4.0f, 8.0f}, 1.0);
}

TEST(IoRaw, BigEndianRead) {
  ScratchDir dir;
  // uint16 0x0102 = 258 and 0xFF00 = 65280, stored most significant byte first.
  const auto u16 = dir.write("u16.raw", std::string("\x01\x02\xff\x00", 4));
  const Volume a = volren::read_raw(u16, {2, 1, 1}, SampleType::uint16, volren::Endian::big);
  EXPECT_EQ(a.view<std::uint16_t>()[0], 258);
  EXPECT_EQ(a.view<std::uint16_t>()[1], 65280);
  const Volume a_le = volren::read_raw(u16, {2, 1, 1}, SampleType::uint16);
  EXPECT_EQ(a_le.view<std::uint16_t>()[0], 0x0201);
  // float32 1.5 = 0x3FC00000, -2 = 0xC0000000.
  const auto f32 = dir.write("f32.raw", std::string("\x3f\xc0\x00\x00\xc0\x00\x00\x00", 8));
  const Volume b = volren::read_raw(f32, {1, 1, 2}, SampleType::float32, volren::Endian::big);
  EXPECT_EQ(b.at(0, 0, 0), 1.5f);
  EXPECT_EQ(b.at(0, 0, 1), -2.0f);
}

TEST(IoRaw, ErrorsNameTheFile) {
  ScratchDir dir;
  const auto missing = dir / "nothere.raw";
  expect_error(
      [&] {
        volren::read_raw(missing, {2, 2, 2}, SampleType::uint8);
      },
      ErrorCategory::io, {missing.string()});
  const auto truncated = dir.write("short.raw", std::string(999, '\x07'));
  expect_error(
      [&] {
        volren::read_raw(truncated, {10, 10, 10}, SampleType::uint8);
      },
      ErrorCategory::io, {truncated.string(), "999", "1000"});
  // float32: 10x10x10 needs 4000 bytes.
  expect_error(
      [&] {
        volren::read_raw(truncated, {10, 10, 10}, SampleType::float32);
      },
      ErrorCategory::io, {"999", "4000"});
  expect_error(
      [&] {
        volren::read_raw(truncated, {0, 10, 10}, SampleType::uint8);
      },
      ErrorCategory::invalid_argument, {"dims"});
  expect_error(
      [&] {
        volren::read_raw(dir.path(), {1, 1, 1}, SampleType::uint8);
      },
      ErrorCategory::io, {dir.path().string()});
  const auto unwritable = dir / "no_such_dir" / "v.raw";
  expect_error([&] { volren::write_raw(unwritable, Volume::constant(1.0f)); }, ErrorCategory::io,
               {unwritable.string()});
  EXPECT_THROW(volren::parse_endian("middle"), Error);
}

// ---- atomic writes ----------------------------------------------------------------------------

TEST(IoAtomic, FailedWritesKeepTheExistingFile) {
  ScratchDir dir;
  const std::string good = "good contents";
  const auto target = dir.write("out.npy", good);
  const auto png_target = dir.write("out.png", good);

  Image broken(4, 4);
  broken.rgba.resize(7);  // fails validation before anything is written
  EXPECT_THROW(volren::write_npy(target, broken), Error);
  EXPECT_THROW(volren::write_png(png_target, broken), Error);
  EXPECT_THROW(volren::write_png(png_target, Image(2, 2), 4), Error);
  EXPECT_EQ(ScratchDir::read(target), good);
  EXPECT_EQ(ScratchDir::read(png_target), good);

  // A directory where the file should be: error naming it, directory untouched.
  fs::create_directory(dir / "sub.npy");
  expect_error([&] { volren::write_npy(dir / "sub.npy", Image(1, 1)); }, ErrorCategory::io,
               {(dir / "sub.npy").string()});
  EXPECT_TRUE(fs::is_directory(dir / "sub.npy"));
  EXPECT_EQ(entries(dir.path()).size(), 3u) << "no temporary file left behind";
}

TEST(IoAtomic, WriteFailingMidwayKeepsTheExistingFile) {
  // Root ignores permissions, but not RLIMIT_FSIZE: cap file sizes below what the image needs
  // so the write itself fails (EFBIG) after part of the data went out.
  ScratchDir dir;
  const std::string good(100, 'g');
  const auto target = dir.write("big.npy", good);
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  if (old.rlim_max != RLIM_INFINITY && old.rlim_max < 4096) GTEST_SKIP() << "hard limit too low";
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  std::string what;
  try {
    volren::write_npy(target, Image(64, 64));  // 64 KiB of data
  } catch (const Error& e) {
    threw = true;
    what = e.what();
    EXPECT_EQ(e.category(), ErrorCategory::io);
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_TRUE(threw);
  EXPECT_NE(what.find(target.string()), std::string::npos) << what;
  EXPECT_EQ(ScratchDir::read(target), good);
  EXPECT_EQ(entries(dir.path()).size(), 1u) << "no temporary file left behind";
}

TEST(IoAtomic, SuccessfulWriteReplacesTheFile) {
  ScratchDir dir;
  const auto target = dir.write("v.raw", "old");
  volren::write_raw(target, Volume::from_vector<std::uint8_t>({2, 1, 1}, {7, 9}));
  EXPECT_EQ(ScratchDir::read(target), std::string("\x07\x09", 2));
  volren::write_text_file(dir / "t.json", "{}\n");
  EXPECT_EQ(ScratchDir::read(dir / "t.json"), "{}\n");
  EXPECT_EQ(entries(dir.path()).size(), 2u);
}

}  // namespace
