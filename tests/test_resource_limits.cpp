// Resource limits: sizes are checked before anything is allocated, so an absurd or
// corrupt size is a clear volren::Error -- never std::bad_alloc, an allocator abort under
// AddressSanitizer, or a heap overflow from a wrapped size computation.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/io.hpp"
#include "volren/limits.hpp"
#include "volren/phantom.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace {

using volren::Dims;
using volren::Error;
using volren::ErrorCategory;
using volren::SampleType;
using volren::Volume;
using volren::test::ScratchDir;

constexpr std::size_t kMiB = std::size_t{1} << 20;
constexpr std::size_t kSizeMax = std::numeric_limits<std::size_t>::max();

// Sets the host-memory limit for one test and restores the default afterwards.
class HostLimit {
 public:
  explicit HostLimit(std::size_t bytes) { volren::set_max_host_bytes(bytes); }
  ~HostLimit() { volren::set_max_host_bytes(0); }
  HostLimit(const HostLimit&) = delete;
  HostLimit& operator=(const HostLimit&) = delete;
};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Runs `f`, which must throw volren::Error of `category`; returns the error.
template <class F>
Error expect_error(F&& f, ErrorCategory category) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), category) << e.what();
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw " << typeid(e).name() << " (" << e.what() << "), not volren::Error";
    return Error(ErrorCategory::internal, "test", "wrong exception type");
  }
  ADD_FAILURE() << "did not throw";
  return Error(ErrorCategory::internal, "test", "no exception");
}

TEST(ParseByteSize, AcceptsPlainCountsAndBinarySuffixes) {
  using volren::parse_byte_size;
  EXPECT_EQ(parse_byte_size("4096", "m"), 4096u);
  EXPECT_EQ(parse_byte_size("1", "m"), 1u);
  EXPECT_EQ(parse_byte_size("2k", "m"), 2048u);
  EXPECT_EQ(parse_byte_size("512M", "m"), 512u * kMiB);
  EXPECT_EQ(parse_byte_size("8gb", "m"), std::size_t{8} << 30);
  EXPECT_EQ(parse_byte_size("1.5GiB", "m"), std::size_t{3} << 29);
  EXPECT_EQ(parse_byte_size("2T", "m"), std::size_t{2} << 40);
  EXPECT_EQ(parse_byte_size("100B", "m"), 100u);
}

TEST(ParseByteSize, RejectsMalformedZeroAndOverflow) {
  for (const char* bad : {"", "abc", "0", "0.4", "1.2.3", ".", "5X", "-1", "12 M", "1MiBB", "M",
                          "99999999999T", "18446744073709551616"}) {
    const Error e = expect_error([&] { (void)volren::parse_byte_size(bad, "--max-memory"); },
                                 ErrorCategory::invalid_argument);
    EXPECT_EQ(e.argument(), "--max-memory") << bad;
    EXPECT_TRUE(contains(e.what(), std::string("\"") + bad + "\"")) << e.what();
  }
}

TEST(HostLimit, SetAndRestoreDefault) {
  const std::size_t def = volren::max_host_bytes();
  EXPECT_GT(def, 64 * kMiB);  // the default is the machine's memory, not a small constant
  {
    HostLimit limit(3 * kMiB);
    EXPECT_EQ(volren::max_host_bytes(), 3 * kMiB);
  }
  EXPECT_EQ(volren::max_host_bytes(), def);
}

TEST(HostLimit, ZerosIsCheckedBeforeAllocatingAndNamesTheSizes) {
  HostLimit limit(1 * kMiB);
  // 1024 x 1024 float32 = 4 MiB > 1 MiB.
  const Error e = expect_error([] { (void)Volume::zeros({1024, 1024, 1}, SampleType::float32); },
                               ErrorCategory::out_of_host_memory);
  EXPECT_EQ(e.argument(), "dims");
  EXPECT_TRUE(contains(e.what(), "4194304 bytes")) << e.what();
  EXPECT_TRUE(contains(e.what(), "1048576 bytes")) << e.what();
  // The same bytes as uint8 (1 MiB / 4) fit.
  EXPECT_NO_THROW((void)Volume::zeros({512, 512, 1}, SampleType::uint8));
}

TEST(HostLimit, LiveVolumesCountAndAreReleased) {
  const std::size_t before = volren::host_bytes_in_use();
  HostLimit limit(before + 1 * kMiB);
  std::optional<Volume> first = Volume::zeros({600 * 1024, 1, 1}, SampleType::uint8);
  EXPECT_EQ(volren::host_bytes_in_use(), before + 600 * 1024);
  {
    const Volume copy = *first;  // a handle, not new storage
    EXPECT_EQ(volren::host_bytes_in_use(), before + 600 * 1024);
  }
  // 600 KiB held + 600 KiB asked > 1 MiB: the error says what is already held.
  const Error e = expect_error([] { (void)Volume::zeros({600 * 1024, 1, 1}, SampleType::uint8); },
                               ErrorCategory::out_of_host_memory);
  EXPECT_TRUE(contains(e.what(), "already held")) << e.what();
  EXPECT_THROW((void)first->clone(), Error);
  first.reset();
  EXPECT_EQ(volren::host_bytes_in_use(), before);
  EXPECT_NO_THROW((void)Volume::zeros({600 * 1024, 1, 1}, SampleType::uint8));
}

TEST(HostLimit, ReservationsAreCheckedAndCountUntilReleased) {
  const std::size_t before = volren::host_bytes_in_use();
  HostLimit limit(before + 1 * kMiB);
  std::optional<volren::HostMemoryReservation> held(std::in_place, 600 * 1024, "buffer");
  EXPECT_EQ(volren::host_bytes_in_use(), before + 600 * 1024);
  // The reservation and a volume share the limit.
  const Error e = expect_error(
      [] {
        (void)Volume::zeros({600 * 1024, 1, 1}, SampleType::uint8);
      },
      ErrorCategory::out_of_host_memory);
  EXPECT_TRUE(contains(e.what(), "already held")) << e.what();
  const Error big = expect_error([] { volren::HostMemoryReservation r(2 * kMiB, "second"); },
                                 ErrorCategory::out_of_host_memory);
  EXPECT_EQ(big.argument(), "second");
  volren::HostMemoryReservation moved = std::move(*held);
  held.reset();
  EXPECT_EQ(volren::host_bytes_in_use(), before + 600 * 1024);
  moved.release();
  EXPECT_EQ(volren::host_bytes_in_use(), before);
  expect_error([] { volren::HostMemoryReservation r(kSizeMax / 2, 4, "count"); },
               ErrorCategory::out_of_host_memory);
  EXPECT_EQ(volren::host_bytes_in_use(), before);
}

TEST(HostLimit, ReadRawChecksAfterTheSizeMatchesAndBeforeReading) {
  ScratchDir dir;
  const auto path = dir.write("big.raw", std::string(2 * kMiB, '\x01'));
  HostLimit limit(1 * kMiB);
  const Error e = expect_error(
      [&] { (void)volren::read_raw(path, {1024, 1024, 2}, SampleType::uint8); },
      ErrorCategory::out_of_host_memory);
  EXPECT_EQ(e.argument(), path.string());
  // A size mismatch is still reported as that, not as a memory problem.
  expect_error([&] { (void)volren::read_raw(path, {1024, 1024, 3}, SampleType::uint8); },
               ErrorCategory::io);
}

TEST(HostLimit, ReadNpyChecksTheHeaderSize) {
  ScratchDir dir;
  volren::Image img(256, 256);  // 1 MiB of floats
  const auto path = dir / "img.npy";
  volren::write_npy(path, img);
  HostLimit limit(512 * 1024);
  const Error e =
      expect_error([&] { (void)volren::read_npy(path); }, ErrorCategory::out_of_host_memory);
  EXPECT_EQ(e.argument(), path.string());
}

// Regression: h = w = 2^30 makes h*w*4*sizeof(float) wrap to 0 in 64 bits, so a header with no
// data at all passed the size check and Image(w, h) threw std::length_error.
TEST(HostLimit, NpyShapeWhoseByteCountWrapsIsRejected) {
  ScratchDir dir;
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (1073741824, 1073741824, 4), }";
  header.append(64 - (10 + header.size() + 1) % 64, ' ');
  header.push_back('\n');
  std::string file = "\x93NUMPY\x01";
  file.push_back('\0');
  file.push_back(static_cast<char>(header.size() & 0xff));
  file.push_back(static_cast<char>(header.size() >> 8));
  file += header;
  const auto path = dir.write("wrap.npy", file);
  const Error e = expect_error([&] { (void)volren::read_npy(path); }, ErrorCategory::io);
  EXPECT_EQ(e.argument(), path.string());
}

TEST(DimsOverflow, CountAndEveryConstructorReject) {
  const Dims huge{std::size_t{1} << 32, std::size_t{1} << 32, std::size_t{1} << 32};
  expect_error([&] { (void)huge.count(); }, ErrorCategory::invalid_argument);
  expect_error([&] { (void)Volume::zeros(huge, SampleType::uint8); },
               ErrorCategory::invalid_argument);
  std::vector<float> one(1);
  expect_error([&] { (void)Volume::borrow(huge, one.data(), 1); },
               ErrorCategory::invalid_argument);
  ScratchDir dir;
  const auto path = dir.write("v.raw", "abcd");
  expect_error([&] { (void)volren::read_raw(path, huge, SampleType::uint8); },
               ErrorCategory::invalid_argument);
  // count fits size_t but count * 4 bytes does not.
  const Dims bytes_overflow{kSizeMax / 2, 1, 1};
  expect_error([&] { (void)volren::read_raw(path, bytes_overflow, SampleType::float32); },
               ErrorCategory::invalid_argument);
  expect_error([&] { (void)Volume::zeros(bytes_overflow, SampleType::float32); },
               ErrorCategory::out_of_host_memory);
}

// Regression: n^3 overflowed size_t for n > 2642245, so the table was allocated with a
// wrapped size (std::length_error or a heap overflow while filling it).
TEST(HostLimit, IlluminationTableSizeIsCheckedWithoutOverflow) {
  for (int n : {3000000, std::numeric_limits<int>::max()}) {
    const Error e = expect_error([&] { (void)volren::henyey_greenstein(n, 0.5f); },
                                 ErrorCategory::out_of_host_memory);
    EXPECT_EQ(e.argument(), "n");
  }
  // 64^3 floats = 1 MiB fits exactly; 65^3 does not.
  HostLimit limit(volren::host_bytes_in_use() + 1 * kMiB);
  EXPECT_NO_THROW((void)volren::henyey_greenstein_physical(64, 0.5f));
  expect_error([] { (void)volren::henyey_greenstein_physical(65, 0.5f); },
               ErrorCategory::out_of_host_memory);
}

TEST(HostLimit, PhantomFailsBeforeTheLayoutWork) {
  volren::PhantomOptions options;
  options.dims = {std::size_t{1} << 20, std::size_t{1} << 20, 1};  // 2 x 4 TiB
  const Error e = expect_error([&] { (void)volren::make_phantom(options); },
                               ErrorCategory::out_of_host_memory);
  EXPECT_EQ(e.argument(), "dims");
}

TEST(HostLimit, RenderChecksTheImageAndTheRendererStaysUsable) {
  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  options.threads = 2;
  volren::Renderer renderer(options);
  volren::Pass pass;
  pass.emission = Volume::constant(1.0f);
  pass.absorption = Volume::constant(1.0f);
  volren::Camera camera;
  const volren::Image small = renderer.render(pass, camera, 8, 8);
  {
    HostLimit limit(1 * kMiB);
    // 512 x 512 x 16 bytes = 4 MiB.
    const Error e = expect_error([&] { (void)renderer.render(pass, camera, 512, 512); },
                                 ErrorCategory::out_of_host_memory);
    EXPECT_EQ(e.argument(), "width x height");
  }
  const volren::Image again = renderer.render(pass, camera, 8, 8);
  EXPECT_EQ(again.rgba, small.rgba);
}

TEST(HostLimit, SceneFilesNameTheKeyOfAnOversizedVolume) {
  HostLimit limit(1 * kMiB);
  const std::string scene = R"({
    "image": {"width": 4, "height": 4},
    "volumes": {"big": {"phantom": {"channel": "anatomy", "size": [1000, 1000, 1000]}},
                "hg": {"henyey_greenstein": {"size": 1024}}},
    "passes": [{"emission": "big", "absorption": "big", "illumination": "hg"}]
  })";
  const Error e = expect_error([&] { (void)volren::parse_scene(scene, "."); },
                               ErrorCategory::out_of_host_memory);
  EXPECT_TRUE(contains(e.argument(), "volumes.")) << e.argument();
}

TEST(HostLimit, EnvironmentVariableSetsTheDefault) {
  ::setenv("VOLREN_MAX_MEMORY", "3M", 1);
  volren::set_max_host_bytes(0);
  EXPECT_EQ(volren::max_host_bytes(), 3 * kMiB);
  ::setenv("VOLREN_MAX_MEMORY", "lots", 1);
  expect_error([] { volren::set_max_host_bytes(0); }, ErrorCategory::invalid_argument);
  ::unsetenv("VOLREN_MAX_MEMORY");
  volren::set_max_host_bytes(0);
  EXPECT_GT(volren::max_host_bytes(), 64 * kMiB);
}

TEST(ImageLimit, AboveTheBackendMaximumIsAnErrorNotAnAllocation) {
  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  volren::Renderer renderer(options);
  volren::Pass pass;
  pass.emission = Volume::constant(1.0f);
  pass.absorption = Volume::constant(1.0f);
  const int too_big = renderer.max_image_dimension() + 1;
  const Error e = expect_error(
      [&] { (void)renderer.render(pass, volren::Camera{}, too_big, too_big); },
      ErrorCategory::invalid_argument);
  EXPECT_EQ(e.argument(), "width");
  EXPECT_TRUE(contains(e.what(), std::to_string(renderer.max_image_dimension()))) << e.what();
}

}  // namespace
