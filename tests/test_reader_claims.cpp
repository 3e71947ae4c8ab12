// The volume readers against files that claim more data than they hold, that name special
// files (FIFOs, standard input) for their data, or that are malformed in ways the format
// libraries would repair without a word; the memory a reader needs besides the volume (the
// library's copy before conversion, a decoded chunk or page) counted against the host-memory
// limit; and none of the format libraries printing to stderr meanwhile.
//
// Each file is written here, by hand or through the format's own C API, and the expectations
// come from the file's layout, not from the reader.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "support/scratch_dir.hpp"
#include "test_formats_common.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/limits.hpp"

#if VOLREN_HAVE_HDF5
#include <hdf5.h>
#endif
#if VOLREN_HAVE_TIFF
#include <tiffio.h>
#endif
#if VOLREN_HAVE_NRRD
#include <teem/nrrd.h>
#endif
#if VOLREN_HAVE_NIFTI
#include <nifti2_io.h>
#include <zlib.h>  // linked with the NIfTI libraries
#endif

namespace {

namespace fs = std::filesystem;
using volren::Dims;
using volren::ErrorCategory;
using volren::LoadedVolume;
using volren::test::expect_error;
using volren::test::ScratchDir;

[[maybe_unused]] constexpr std::size_t kMiB = std::size_t{1} << 20;

// Sets the host-memory limit for one test and restores the default afterwards.
class HostLimit {
 public:
  explicit HostLimit(std::size_t bytes) { volren::set_max_host_bytes(bytes); }
  ~HostLimit() { volren::set_max_host_bytes(0); }
  HostLimit(const HostLimit&) = delete;
  HostLimit& operator=(const HostLimit&) = delete;
};

// A FIFO at `path` holding `bytes`, kept open for reading and writing by the test: a reader
// that opens it does not block, and a reader that does not refuse FIFOs reads from it. Such a
// reader would then wait for more data forever, so after a while a watchdog closes the test's
// end (the reader sees the end of the data) and the test fails instead of hanging.
class HeldFifo {
 public:
  HeldFifo(const fs::path& path, const std::string& bytes) {
    std::error_code ignored;
    fs::remove(path, ignored);
    if (::mkfifo(path.c_str(), 0600) != 0) ADD_FAILURE() << "mkfifo " << path;
    fd_ = ::open(path.c_str(), O_RDWR | O_NONBLOCK);
    if (fd_ < 0) ADD_FAILURE() << "open " << path;
    if (!bytes.empty() &&
        ::write(fd_, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size())) {
      ADD_FAILURE() << "write " << path;
    }
    watchdog_ = std::thread([this] {
      std::unique_lock lock(mutex_);
      if (!done_.wait_for(lock, std::chrono::seconds(10), [this] { return finished_; })) {
        ::close(fd_);
        fd_ = -1;
      }
    });
  }
  ~HeldFifo() {
    {
      std::lock_guard lock(mutex_);
      finished_ = true;
    }
    done_.notify_all();
    watchdog_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  HeldFifo(const HeldFifo&) = delete;
  HeldFifo& operator=(const HeldFifo&) = delete;

 private:
  int fd_ = -1;
  std::mutex mutex_;
  std::condition_variable done_;
  bool finished_ = false;
  std::thread watchdog_;
};

// The helpers below serve the formats this build has, hence [[maybe_unused]].

// Runs `read` and expects it to succeed without anything on stderr.
[[maybe_unused]] LoadedVolume read_quietly(const std::function<LoadedVolume()>& read) {
  testing::internal::CaptureStderr();
  LoadedVolume v;
  try {
    v = read();
  } catch (...) {
    (void)testing::internal::GetCapturedStderr();
    throw;
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "a library printed to stderr";
  return v;
}

[[maybe_unused]] bool has_warning(const LoadedVolume& v, const std::string& part) {
  for (const std::string& w : v.warnings) {
    if (w.find(part) != std::string::npos) return true;
  }
  return false;
}

template <class T>
[[maybe_unused]] std::string bytes_of(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// 2^18 float64 values (2 MiB; 1 MiB as float32): the size the conversion tests use.
constexpr Dims kConvertDims{64, 64, 64};
[[maybe_unused]] std::vector<double> ramp_doubles() {
  std::vector<double> v(kConvertDims.count());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i % 1000) - 500.0;
  return v;
}

// Reads `read` (a float64 file of kConvertDims) under two limits: with room for the volume and
// the library's float64 copy but not both at once it must fail for lack of memory; with room
// for both it must succeed, holding only the volume afterwards.
[[maybe_unused]] void expect_conversion_counted(const std::function<LoadedVolume()>& read,
                                                std::size_t transient_bytes,
                                                const std::string& argument) {
  const std::size_t volume = kConvertDims.count() * sizeof(float);
  const std::size_t before = volren::host_bytes_in_use();
  // Each of the two fits the lower limit alone; together they need the upper one.
  const std::size_t margin = transient_bytes / 4;
  ASSERT_LT(margin, std::min(volume, transient_bytes));
  {
    HostLimit limit(before + volume + transient_bytes - margin);
    expect_error([&] { (void)read(); }, ErrorCategory::out_of_host_memory, {argument});
  }
  EXPECT_EQ(volren::host_bytes_in_use(), before) << "the failed read left bytes counted";
  HostLimit limit(before + volume + transient_bytes + margin);
  const LoadedVolume v = read_quietly(read);
  EXPECT_EQ(v.volume.dims(), kConvertDims);
  EXPECT_EQ(volren::host_bytes_in_use(), before + volume);
  EXPECT_EQ(v.volume.view<float>()[1001], 1.0f - 500.0f);
}

// ---- NRRD ------------------------------------------------------------------------------------

#if VOLREN_HAVE_NRRD

std::string nrrd_header(const std::string& fields) { return "NRRD0004\n" + fields + "\n"; }

TEST(ReaderClaims, NrrdDetachedDataFileThatIsAFifoIsRefused) {
  ScratchDir dir;
  HeldFifo fifo(dir / "data.raw", "abcd");
  const fs::path header = dir.write(
      "v.nhdr", nrrd_header("type: uchar\ndimension: 1\nsizes: 4\nencoding: raw\ndata file: "
                            "data.raw\n"));
  expect_error([&] { (void)volren::read_nrrd(header); }, ErrorCategory::io,
               {header.string(), (dir / "data.raw").string(), "not a regular file"});
}

TEST(ReaderClaims, NrrdDataFileListAndTemplateAreCheckedFileByFile) {
  ScratchDir dir;
  dir.write("a.raw", "ab");
  HeldFifo fifo(dir / "b.raw", "cd");
  const fs::path list = dir.write(
      "list.nhdr",
      nrrd_header("type: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\ndata file: LIST\na.raw\n"
                  "b.raw"));
  expect_error([&] { (void)volren::read_nrrd(list); }, ErrorCategory::io,
               {(dir / "b.raw").string(), "data file 2 of 2", "not a regular file"});
  dir.write("s001.raw", "ab");
  HeldFifo fifo2(dir / "s002.raw", "cd");
  const fs::path numbered = dir.write(
      "numbered.nhdr", nrrd_header("type: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\n"
                                   "data file: s%03d.raw 1 2 1\n"));
  expect_error([&] { (void)volren::read_nrrd(numbered); }, ErrorCategory::io,
               {(dir / "s002.raw").string(), "not a regular file"});
  // The same headers with regular files read.
  fs::remove(dir / "b.raw");
  dir.write("b.raw", "cd");
  const LoadedVolume v = read_quietly([&] { return volren::read_nrrd(list); });
  EXPECT_EQ(v.volume.dims(), (Dims{2, 2, 1}));
  EXPECT_EQ(v.volume.view<std::uint8_t>()[3], 'd');
}

TEST(ReaderClaims, NrrdStandardInputAsDataFileIsRefused) {
  ScratchDir dir;
  const fs::path header = dir.write(
      "v.nhdr", nrrd_header("type: uchar\ndimension: 1\nsizes: 4\nencoding: raw\ndata file: -\n"));
  // teem would read standard input: give it an empty one so a failure cannot wait on a terminal.
  const int saved = ::dup(0);
  const int null = ::open("/dev/null", O_RDONLY);
  ::dup2(null, 0);
  ::close(null);
  expect_error([&] { (void)volren::read_nrrd(header); }, ErrorCategory::io,
               {header.string(), "standard input"});
  ::dup2(saved, 0);
  ::close(saved);
}

TEST(ReaderClaims, NrrdRawHeaderClaimingMoreThanTheFileHoldsFailsBeforeAllocating) {
  ScratchDir dir;
  const fs::path big = dir.write(
      "big.nrrd", nrrd_header("type: float\ndimension: 3\nsizes: 4000 4000 4000\nendian: little\n"
                              "encoding: raw\n") +
                      "1234");
  expect_error(
      [&] { (void)volren::read_nrrd(big); }, ErrorCategory::io,
      {big.string(), "claims 4000x4000x4000 float32", "256000000000 bytes", "holds 4 bytes"});
  // A claim below the host limit: teem would have allocated it.
  HostLimit limit(volren::host_bytes_in_use() + 4 * kMiB);
  const fs::path small = dir.write(
      "small.nrrd", nrrd_header("type: float\ndimension: 2\nsizes: 512 256\nendian: little\n"
                                "encoding: raw\n") +
                        std::string(96, 'x'));
  expect_error([&] { (void)volren::read_nrrd(small); }, ErrorCategory::io,
               {"claims 512x256 float32", "524288 bytes", "holds 96 bytes"});
}

#if VOLREN_HAVE_NIFTI
TEST(ReaderClaims, NrrdGzipClaimBeyondTheDeflateBoundFails) {
  ScratchDir dir;
  const std::string zeros(1000, '\0');
  uLongf packed_size = compressBound(zeros.size());
  std::string packed(packed_size, '\0');
  // A gzip stream (windowBits 31) of 1000 zero bytes.
  z_stream z{};
  ASSERT_EQ(deflateInit2(&z, 9, Z_DEFLATED, 31, 9, Z_DEFAULT_STRATEGY), Z_OK);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(zeros.data()));
  z.avail_in = static_cast<uInt>(zeros.size());
  z.next_out = reinterpret_cast<Bytef*>(packed.data());
  z.avail_out = static_cast<uInt>(packed.size());
  ASSERT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  packed.resize(z.total_out);
  deflateEnd(&z);
  const fs::path p = dir.write(
      "v.nrrd",
      nrrd_header("type: uchar\ndimension: 3\nsizes: 256 256 256\nencoding: gzip\n") + packed);
  expect_error([&] { (void)volren::read_nrrd(p); }, ErrorCategory::io,
               {"claims 256x256x256 uint8",
                "holds " + std::to_string(packed.size()) + " bytes of gzip data", "1100:1"});
}
#endif  // VOLREN_HAVE_NIFTI

// bzip2 has no useful bound: a legitimately extreme ratio reads, a claim its stream does not
// decompress to fails before teem allocates it.
TEST(ReaderClaims, NrrdBzip2IsCountedBeforeTeemAllocates) {
  if (!nrrdEncodingBzip2->available()) GTEST_SKIP() << "teem without bzip2";
  ScratchDir dir;
  std::vector<std::uint8_t> zeros(std::size_t{256} * 256 * 64, 0);
  zeros[12345] = 7;
  Nrrd* n = nrrdNew();
  ASSERT_EQ(nrrdWrap_va(n, zeros.data(), nrrdTypeUChar, 3u, std::size_t{256}, std::size_t{256},
                        std::size_t{64}),
            0);
  NrrdIoState* nio = nrrdIoStateNew();
  nio->encoding = nrrdEncodingBzip2;
  const fs::path p = dir / "v.nrrd";
  ASSERT_EQ(nrrdSave(p.c_str(), n, nio), 0);
  nrrdIoStateNix(nio);
  nrrdNix(n);
  ASSERT_LT(fs::file_size(p), zeros.size() / 1100) << "the test needs a ratio beyond 1100:1";
  const LoadedVolume v = read_quietly([&] { return volren::read_nrrd(p); });
  ASSERT_EQ(v.volume.dims(), (Dims{256, 256, 64}));
  EXPECT_EQ(v.volume.view<std::uint8_t>()[12345], 7);
  EXPECT_EQ(v.volume.view<std::uint8_t>()[12346], 0);

  std::string file = ScratchDir::read(p);
  const std::size_t at = file.find("sizes: 256 256 64\n");
  ASSERT_NE(at, std::string::npos);
  file.replace(at, 18, "sizes: 256 256 256\n");
  const fs::path lying = dir.write("lying.nrrd", file);
  HostLimit limit(volren::host_bytes_in_use() + 64 * kMiB);
  expect_error([&] { (void)volren::read_nrrd(lying); }, ErrorCategory::io,
               {"claims 256x256x256 uint8", "decompress to 4194304 bytes"});
}

TEST(ReaderClaims, NrrdBytesAfterRawDataAreAWarningNotPrinted) {
  ScratchDir dir;
  const fs::path p = dir.write(
      "v.nrrd", nrrd_header("type: uchar\ndimension: 1\nsizes: 4\nencoding: raw\n") + "abcdefgh");
  const LoadedVolume v = read_quietly([&] { return volren::read_nrrd(p); });
  EXPECT_EQ(v.volume.dims(), (Dims{4, 1, 1}));
  EXPECT_EQ(v.volume.view<std::uint8_t>()[3], 'd');
  EXPECT_TRUE(has_warning(v, "4 bytes after its data")) << testing::PrintToString(v.warnings);
}

TEST(ReaderClaims, NrrdFloat64ConversionCountsTeemsBufferAndTheVolume) {
  ScratchDir dir;
  const fs::path p = dir.write(
      "v.nrrd", nrrd_header("type: double\ndimension: 3\nsizes: 64 64 64\nendian: little\n"
                            "encoding: raw\n") +
                    bytes_of(ramp_doubles()));
  expect_conversion_counted([&] { return volren::read_nrrd(p); },
                            kConvertDims.count() * sizeof(double), p.string());
}

#endif  // VOLREN_HAVE_NRRD

// ---- HDF5 ------------------------------------------------------------------------------------

#if VOLREN_HAVE_HDF5

// A dataset /v of `shape` uint8 (C order) whose storage `configure` sets up on the creation
// property list; `data` is written when given.
void write_hdf5_dataset(const fs::path& file, const std::vector<hsize_t>& shape,
                        const std::vector<hsize_t>& max_shape,
                        const std::function<void(hid_t)>& configure, const void* data,
                        hid_t type = H5T_STD_U8LE, hid_t memory_type = H5T_NATIVE_UINT8) {
  const hid_t f = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t space = H5Screate_simple(static_cast<int>(shape.size()), shape.data(),
                                       max_shape.empty() ? nullptr : max_shape.data());
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  configure(dcpl);
  const hid_t ds = H5Dcreate2(f, "/v", type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  if (data != nullptr) {
    ASSERT_GE(H5Dwrite(ds, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
  }
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Fclose(f);
}

TEST(ReaderClaims, Hdf5ExternalFileThatIsAFifoIsRefused) {
  ScratchDir dir;
  const fs::path external = dir / "ext.raw";
  const std::vector<std::uint8_t> data(24, 5);
  write_hdf5_dataset(
      dir / "v.h5", {2, 3, 4}, {},
      [&](hid_t dcpl) { H5Pset_external(dcpl, external.c_str(), 0, 24); }, data.data());
  ASSERT_EQ(fs::file_size(external), 24u);
  const LoadedVolume ok = read_quietly([&] { return volren::read_hdf5(dir / "v.h5", "/v"); });
  EXPECT_EQ(ok.volume.view<std::uint8_t>()[23], 5);
  HeldFifo fifo(external, std::string(24, '\x05'));
  expect_error([&] { (void)volren::read_hdf5(dir / "v.h5", "/v"); }, ErrorCategory::io,
               {external.string(), "not a regular file"});
}

TEST(ReaderClaims, Hdf5ExternalFileShorterThanTheDatasetFails) {
  ScratchDir dir;
  const fs::path external = dir / "ext.raw";
  const std::vector<std::uint8_t> data(240, 5);
  write_hdf5_dataset(
      dir / "v.h5", {2, 3, 40}, {},
      [&](hid_t dcpl) { H5Pset_external(dcpl, external.c_str(), 0, H5F_UNLIMITED); }, data.data());
  fs::resize_file(external, 100);
  expect_error([&] { (void)volren::read_hdf5(dir / "v.h5", "/v"); }, ErrorCategory::io,
               {"claims 40x3x2 uint8", "holds 100 bytes"});
}

TEST(ReaderClaims, Hdf5ExternalLinkToAFifoIsRefused) {
  ScratchDir dir;
  const std::vector<std::uint8_t> data(24, 9);
  write_hdf5_dataset(
      dir / "target.h5", {2, 3, 4}, {}, [](hid_t) {}, data.data());
  const hid_t f = H5Fcreate((dir / "links.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(
      H5Lcreate_external((dir / "target.h5").c_str(), "/v", f, "/ok", H5P_DEFAULT, H5P_DEFAULT), 0);
  ASSERT_GE(
      H5Lcreate_external((dir / "fifo.h5").c_str(), "/v", f, "/fifo", H5P_DEFAULT, H5P_DEFAULT), 0);
  H5Fclose(f);
  const LoadedVolume ok = read_quietly([&] { return volren::read_hdf5(dir / "links.h5", "/ok"); });
  EXPECT_EQ(ok.volume.view<std::uint8_t>()[0], 9);
  HeldFifo fifo(dir / "fifo.h5", std::string(64, '\0'));
  expect_error([&] { (void)volren::read_hdf5(dir / "links.h5", "/fifo"); }, ErrorCategory::io,
               {(dir / "fifo.h5").string(), "not a regular file"});
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
}

// Extended after writing one chunk: the dataset claims 16 MiB, its one chunk holds a few KiB.
TEST(ReaderClaims, Hdf5ChunkedDatasetClaimingMoreThanItsChunksCanHoldFails) {
  ScratchDir dir;
  std::vector<std::uint8_t> chunk(64 * 64);
  std::mt19937 random(3);
  for (auto& v : chunk) v = static_cast<std::uint8_t>(random());
  const fs::path p = dir / "v.h5";
  write_hdf5_dataset(
      p, {1, 64, 64}, {H5S_UNLIMITED, 64, 64},
      [](hid_t dcpl) {
        const hsize_t c[3] = {1, 64, 64};
        H5Pset_chunk(dcpl, 3, c);
        H5Pset_deflate(dcpl, 6);
      },
      chunk.data());
  const LoadedVolume ok = read_quietly([&] { return volren::read_hdf5(p, "/v"); });
  EXPECT_EQ(ok.volume.view<std::uint8_t>()[100], chunk[100]);
  {
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t ds = H5Dopen2(f, "/v", H5P_DEFAULT);
    const hsize_t bigger[3] = {4096, 64, 64};
    ASSERT_GE(H5Dset_extent(ds, bigger), 0);
    H5Dclose(ds);
    H5Fclose(f);
  }
  expect_error([&] { (void)volren::read_hdf5(p, "/v"); }, ErrorCategory::io,
               {"claims 64x64x4096 uint8", "16777216 bytes", "its chunks hold", "1100:1"});
}

TEST(ReaderClaims, Hdf5ContiguousDatasetNeverWrittenFails) {
  ScratchDir dir;
  const fs::path p = dir / "v.h5";
  write_hdf5_dataset(
      p, {64, 64, 64}, {}, [](hid_t dcpl) { H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_LATE); },
      nullptr);
  expect_error([&] { (void)volren::read_hdf5(p, "/v"); }, ErrorCategory::io,
               {"claims 64x64x64 uint8", "stores no data"});
}

// One flipped byte in the dataspace message (dims and max dims): the x extent 13 becomes
// 13 + 65536. libhdf5 itself refuses that for contiguous data; for chunked data it would read
// the chunks never written as the fill value.
void flip_extent_byte(const fs::path& p) {
  std::string file = ScratchDir::read(p);
  std::string dims(24, '\0');
  const std::uint64_t shape[3] = {7, 11, 13};
  std::memcpy(dims.data(), shape, 24);
  std::size_t at = file.find(dims);
  ASSERT_NE(at, std::string::npos);
  for (; at != std::string::npos; at = file.find(dims, at + 1)) file[at + 16 + 2] ^= 1;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << file;
}

TEST(ReaderClaims, Hdf5FlippedExtentByteFails) {
  ScratchDir dir;
  std::vector<std::uint8_t> data(7 * 11 * 13, 1);
  write_hdf5_dataset(
      dir / "contiguous.h5", {7, 11, 13}, {}, [](hid_t) {}, data.data());
  flip_extent_byte(dir / "contiguous.h5");
  expect_error([&] { (void)volren::read_hdf5(dir / "contiguous.h5", "/v"); }, ErrorCategory::io,
               {(dir / "contiguous.h5").string()});
  write_hdf5_dataset(
      dir / "chunked.h5", {7, 11, 13}, {},
      [](hid_t dcpl) {
        const hsize_t c[3] = {7, 11, 13};
        H5Pset_chunk(dcpl, 3, c);
        H5Pset_deflate(dcpl, 9);
      },
      data.data());
  flip_extent_byte(dir / "chunked.h5");
  expect_error([&] { (void)volren::read_hdf5(dir / "chunked.h5", "/v"); }, ErrorCategory::io,
               {"claims 65549x11x7 uint8", "its chunks hold"});
}

TEST(ReaderClaims, Hdf5Float64ChunkedCountsTheDecodedChunk) {
  ScratchDir dir;
  const fs::path p = dir / "v.h5";
  const std::vector<double> data = ramp_doubles();
  write_hdf5_dataset(
      p, {64, 64, 64}, {},
      [](hid_t dcpl) {
        const hsize_t c[3] = {64, 64, 64};
        H5Pset_chunk(dcpl, 3, c);
        H5Pset_deflate(dcpl, 1);
      },
      data.data(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
  expect_conversion_counted([&] { return volren::read_hdf5(p, "/v"); },
                            kConvertDims.count() * sizeof(double), p.string());
}

#endif  // VOLREN_HAVE_HDF5

// ---- TIFF ------------------------------------------------------------------------------------

#if VOLREN_HAVE_TIFF

// One page of width x height uint8 in the current directory of `t`.
void tiff_page(TIFF* t, std::uint32_t width, std::uint32_t height, std::uint16_t compression,
               std::uint32_t rows_per_strip, std::uint16_t bits = 8,
               std::uint16_t format = SAMPLEFORMAT_UINT) {
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, width);
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, height);
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, bits);
  TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, format);
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, static_cast<std::uint16_t>(1));
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, static_cast<std::uint16_t>(PHOTOMETRIC_MINISBLACK));
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, static_cast<std::uint16_t>(PLANARCONFIG_CONTIG));
  TIFFSetField(t, TIFFTAG_COMPRESSION, compression);
  TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, rows_per_strip);
}

#if VOLREN_HAVE_NIFTI
std::string deflate_bytes(const std::string& in) {
  uLongf size = compressBound(in.size());
  std::string out(size, '\0');
  compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(in.data()),
            in.size(), 9);
  out.resize(size);
  return out;
}

// A 4000 x 4000 page whose one deflate strip is the stream of 1000 zeros.
TEST(ReaderClaims, TiffCompressedPageClaimingMoreThanItHoldsFails) {
  ScratchDir dir;
  const fs::path p = dir / "v.tif";
  TIFF* t = TIFFOpen(p.c_str(), "w");
  ASSERT_NE(t, nullptr);
  tiff_page(t, 4000, 4000, COMPRESSION_ADOBE_DEFLATE, 4000);
  const std::string strip = deflate_bytes(std::string(1000, '\0'));
  ASSERT_EQ(TIFFWriteRawStrip(t, 0, const_cast<char*>(strip.data()), strip.size()),
            static_cast<tmsize_t>(strip.size()));
  TIFFWriteDirectory(t);
  TIFFClose(t);
  HostLimit limit(volren::host_bytes_in_use() + 64 * kMiB);
  expect_error([&] { (void)volren::read_tiff_stack(p); }, ErrorCategory::io,
               {"claims 4000x4000x1 uint8", "16000000 bytes",
                "holds " + std::to_string(strip.size()) + " compressed bytes"});
}
#endif  // VOLREN_HAVE_NIFTI

// A page of zeros compressed far beyond 1100:1 is decoded once to check it, then read.
TEST(ReaderClaims, TiffPageCompressingBeyondTheDeflateBoundReads) {
  std::uint16_t codec = 0;
  for (std::uint16_t c : {std::uint16_t{COMPRESSION_ZSTD}, std::uint16_t{COMPRESSION_LZMA}}) {
    if (codec == 0 && TIFFIsCODECConfigured(c)) codec = c;
  }
  if (codec == 0) GTEST_SKIP() << "libtiff without ZSTD and LZMA";
  ScratchDir dir;
  const fs::path p = dir / "v.tif";
  TIFF* t = TIFFOpen(p.c_str(), "w");
  ASSERT_NE(t, nullptr);
  tiff_page(t, 2048, 2048, codec, 2048);
  std::vector<std::uint8_t> row(2048, 0);
  for (std::uint32_t y = 0; y < 2048; ++y) {
    row[0] = y == 1000 ? 3 : 0;
    ASSERT_GE(TIFFWriteScanline(t, row.data(), y, 0), 0);
  }
  TIFFWriteDirectory(t);
  TIFFClose(t);
  ASSERT_LT(fs::file_size(p), std::size_t{2048} * 2048 / 1100);
  const LoadedVolume v = read_quietly([&] { return volren::read_tiff_stack(p); });
  ASSERT_EQ(v.volume.dims(), (Dims{2048, 2048, 1}));
  EXPECT_EQ(v.volume.view<std::uint8_t>()[std::size_t{1000} * 2048], 3);
  EXPECT_EQ(v.volume.view<std::uint8_t>()[std::size_t{1001} * 2048], 0);
}

// Page 0's only strip claims 1024 of its 4096 bytes; libtiff would take the 4096 bytes from
// the strip's offset on, i.e. page 1's directory and data.
TEST(ReaderClaims, TiffShortSingleStripIsAnErrorNotGarbage) {
  ScratchDir dir;
  const fs::path p = dir / "v.tif";
  TIFF* t = TIFFOpen(p.c_str(), "w");
  ASSERT_NE(t, nullptr);
  std::string page(4096, '\x11');
  tiff_page(t, 64, 64, COMPRESSION_NONE, 64);
  ASSERT_EQ(TIFFWriteRawStrip(t, 0, page.data(), 1024), 1024);
  TIFFWriteDirectory(t);
  tiff_page(t, 64, 64, COMPRESSION_NONE, 64);
  ASSERT_EQ(TIFFWriteRawStrip(t, 0, page.data(), 4096), 4096);
  TIFFWriteDirectory(t);
  TIFFClose(t);
  expect_error([&] { (void)volren::read_tiff_stack(p); }, ErrorCategory::io,
               {p.string(), "page 0", "StripByteCounts"});
}

TEST(ReaderClaims, TiffUncompressedStripShorterThanItsRowsFails) {
  ScratchDir dir;
  const fs::path p = dir / "v.tif";
  TIFF* t = TIFFOpen(p.c_str(), "w");
  ASSERT_NE(t, nullptr);
  std::string strip(512, '\x22');
  tiff_page(t, 64, 64, COMPRESSION_NONE, 8);
  for (std::uint32_t s = 0; s < 8; ++s) {
    const tmsize_t n = s == 3 ? 100 : 512;
    ASSERT_EQ(TIFFWriteRawStrip(t, s, strip.data(), n), n);
  }
  TIFFWriteDirectory(t);
  TIFFClose(t);
  expect_error([&] { (void)volren::read_tiff_stack(p); }, ErrorCategory::io,
               {"claims 64x64x1 uint8", "page 0 strip 3 holds 100 of the 512 bytes"});
}

// A hand-made 2 x 2 grey TIFF whose directory lists ImageLength before ImageWidth: libtiff
// warns ("tags are not sorted in ascending order") and reads it.
TEST(ReaderClaims, TiffLibraryWarningsAreReportedNotPrinted) {
  ScratchDir dir;
  std::string f = "II*";
  f.push_back('\0');
  const auto u16 = [&](std::uint16_t v) { f.append(reinterpret_cast<const char*>(&v), 2); };
  const auto u32 = [&](std::uint32_t v) { f.append(reinterpret_cast<const char*>(&v), 4); };
  u32(8);  // first directory
  const std::uint16_t entries = 8;
  const std::uint32_t data_at = 8 + 2 + entries * 12 + 4;
  u16(entries);
  const auto entry = [&](std::uint16_t tag, std::uint16_t type, std::uint32_t value) {
    u16(tag);
    u16(type);
    u32(1);
    if (type == 3) {
      u16(static_cast<std::uint16_t>(value));
      u16(0);
    } else {
      u32(value);
    }
  };
  entry(257, 3, 2);  // ImageLength first: out of order
  entry(256, 3, 2);  // ImageWidth
  entry(258, 3, 8);  // BitsPerSample
  entry(259, 3, 1);  // Compression none
  entry(262, 3, 1);  // Photometric min-is-black
  entry(273, 4, data_at);
  entry(278, 3, 2);  // RowsPerStrip
  entry(279, 4, 4);  // StripByteCounts
  u32(0);            // no next directory
  f += "\x01\x02\x03\x04";
  const fs::path p = dir.write("v.tif", f);
  const LoadedVolume v = read_quietly([&] { return volren::read_tiff_stack(p); });
  EXPECT_EQ(v.volume.view<std::uint8_t>()[3], 4);
  EXPECT_TRUE(has_warning(v, "libtiff: ")) << testing::PrintToString(v.warnings);
  EXPECT_TRUE(has_warning(v, "not sorted")) << testing::PrintToString(v.warnings);
}

TEST(ReaderClaims, TiffFloat64ConversionCountsTheVolumeWhileAPageIsConverted) {
  ScratchDir dir;
  const fs::path p = dir / "v.tif";
  const std::vector<double> data = ramp_doubles();
  TIFF* t = TIFFOpen(p.c_str(), "w");
  ASSERT_NE(t, nullptr);
  for (std::size_t z = 0; z < kConvertDims.z; ++z) {
    tiff_page(t, 64, 64, COMPRESSION_NONE, 64, 64, SAMPLEFORMAT_IEEEFP);
    ASSERT_GE(TIFFWriteEncodedStrip(t, 0, const_cast<double*>(data.data() + z * 4096),
                                    4096 * sizeof(double)),
              0);
    TIFFWriteDirectory(t);
  }
  TIFFClose(t);
  // One page (32 KiB) is decoded at a time, while the volume exists.
  expect_conversion_counted([&] { return volren::read_tiff_stack(p); }, 4096 * sizeof(double),
                            p.string());
}

#endif  // VOLREN_HAVE_TIFF

// ---- NIfTI -----------------------------------------------------------------------------------

#if VOLREN_HAVE_NIFTI

struct Nifti1 {
  std::int16_t dim[8] = {3, 4, 3, 2, 1, 1, 1, 1};
  std::int16_t datatype = DT_UINT8;
  std::int16_t bitpix = 8;
  float pixdim[4] = {1.0f, 0.5f, 0.25f, 2.0f};
  float vox_offset = 352.0f;
  char xyzt_units = NIFTI_UNITS_MICRON;
};

// A single-file NIfTI-1 (.nii): 348-byte header, 4 extension bytes, `data`.
std::string nifti1(const Nifti1& n, const std::string& data) {
  std::string h(352, '\0');
  const auto put = [&](std::size_t at, const void* v, std::size_t size) {
    std::memcpy(&h[at], v, size);
  };
  const std::int32_t size = 348;
  put(0, &size, 4);
  put(40, n.dim, 16);
  put(70, &n.datatype, 2);
  put(72, &n.bitpix, 2);
  put(76, n.pixdim, 16);
  put(108, &n.vox_offset, 4);
  h[123] = n.xyzt_units;
  std::memcpy(&h[344], "n+1\0", 4);
  return h + data;
}

std::string gzip_bytes(const std::string& in) {
  std::string out(compressBound(in.size()) + 64, '\0');
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, 31, 9, Z_DEFAULT_STRATEGY);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

TEST(ReaderClaims, NiftiImageFileThatIsAFifoIsRefused) {
  ScratchDir dir;
  const std::int64_t dims[8] = {3, 4, 3, 2, 1, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, DT_UINT8, 1);
  ASSERT_NE(nim, nullptr);
  ASSERT_EQ(nifti_set_filenames(nim, (dir / "v.hdr").c_str(), 0, 1), 0);
  nim->nifti_type = NIFTI_FTYPE_NIFTI1_2;
  nifti_image_write(nim);
  nifti_image_free(nim);
  ASSERT_TRUE(fs::exists(dir / "v.img"));
  EXPECT_NO_THROW((void)volren::read_nifti(dir / "v.hdr"));
  HeldFifo fifo(dir / "v.img", std::string(24, '\x03'));
  expect_error([&] { (void)volren::read_nifti(dir / "v.hdr"); }, ErrorCategory::io,
               {(dir / "v.img").string(), "not a regular file"});
}

TEST(ReaderClaims, NiftiHeaderClaimingMoreThanTheFileHoldsFailsBeforeAllocating) {
  ScratchDir dir;
  Nifti1 n;
  n.dim[1] = n.dim[2] = n.dim[3] = 256;
  const fs::path p = dir.write("v.nii", nifti1(n, std::string(48, '\x01')));
  // libnifti2 would allocate the 16 MiB the header claims; the file is compared first.
  HostLimit limit(volren::host_bytes_in_use() + 8 * kMiB);
  expect_error([&] { (void)volren::read_nifti(p); }, ErrorCategory::io,
               {"claims 256x256x256 uint8", "16777216 bytes", "holds 48 bytes"});
}

TEST(ReaderClaims, NiftiGzipClaimBeyondTheDeflateBoundFails) {
  ScratchDir dir;
  Nifti1 n;
  n.dim[1] = n.dim[2] = n.dim[3] = 512;
  const std::string gz = gzip_bytes(nifti1(n, std::string(1000, '\0')));
  const fs::path p = dir.write("v.nii.gz", gz);
  HostLimit limit(volren::host_bytes_in_use() + 256 * kMiB);
  expect_error([&] { (void)volren::read_nifti(p); }, ErrorCategory::io,
               {"claims 512x512x512 uint8", "of gzip data", "1100:1"});
}

TEST(ReaderClaims, NiftiDimsOutsideTheStandardAreErrors) {
  ScratchDir dir;
  struct Case {
    int index;
    std::int16_t value;
    std::string message;
  };
  for (const Case& c :
       {Case{0, 0, "dim[0] = 0"}, Case{0, 8, "dim[0] = 8"}, Case{2, -3, "dim[2] = -3"},
        Case{2, 0, "dim[2] = 0"}, Case{3, 0, "dim[3] = 0"}}) {
    Nifti1 n;
    n.dim[c.index] = c.value;
    const fs::path p = dir.write("v.nii", nifti1(n, std::string(24, '\x01')));
    expect_error([&] { (void)volren::read_nifti(p); }, ErrorCategory::invalid_argument,
                 {p.string(), c.message});
  }
}

TEST(ReaderClaims, NiftiVoxOffsetMustBeAByteOffsetPastTheHeader) {
  ScratchDir dir;
  for (float offset : {-100.0f, std::numeric_limits<float>::quiet_NaN(), 10.0f, 352.5f}) {
    Nifti1 n;
    n.vox_offset = offset;
    const fs::path p = dir.write("v.nii", nifti1(n, std::string(24, '\x01')));
    expect_error([&] { (void)volren::read_nifti(p); }, ErrorCategory::invalid_argument,
                 {p.string(), "vox_offset"});
  }
  Nifti1 n;
  n.vox_offset = 1e12f;
  const fs::path p = dir.write("v.nii", nifti1(n, std::string(24, '\x01')));
  expect_error([&] { (void)volren::read_nifti(p); }, ErrorCategory::io,
               {"claims 4x3x2 uint8", "after its vox_offset of 999999995904"});
}

TEST(ReaderClaims, NiftiPixdimNanOrZeroGivesTheDocumentedWarning) {
  ScratchDir dir;
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), 0.0f}) {
    Nifti1 n;
    n.pixdim[2] = bad;
    const fs::path p = dir.write("v.nii", nifti1(n, std::string(24, '\x01')));
    const LoadedVolume v = read_quietly([&] { return volren::read_nifti(p); });
    EXPECT_EQ(v.spacing, (volren::Vec3{1.0f, 1.0f, 1.0f}));
    EXPECT_FALSE(v.spacing_from_file);
    EXPECT_TRUE(has_warning(v, "pixdim[1..3]")) << testing::PrintToString(v.warnings);
    EXPECT_TRUE(has_warning(v, "not a valid spacing")) << testing::PrintToString(v.warnings);
  }
}

// libnifti2 prints "** ERROR: nifti_convert_n1hdr2nim: bad datatype" whatever its debug level.
TEST(ReaderClaims, NiftiRefusalsAreErrorsNotPrinted) {
  ScratchDir dir;
  Nifti1 n;
  n.datatype = 9999;
  const fs::path p = dir.write("v.nii", nifti1(n, std::string(24, '\x01')));
  expect_error([&] { (void)volren::read_nifti(p); }, ErrorCategory::unsupported,
               {p.string(), "type"});
}

TEST(ReaderClaims, NiftiFloat64ConversionCountsLibniftisBufferAndTheVolume) {
  ScratchDir dir;
  Nifti1 n;
  n.dim[1] = n.dim[2] = n.dim[3] = 64;
  n.datatype = DT_FLOAT64;
  n.bitpix = 64;
  const fs::path p = dir.write("v.nii", nifti1(n, bytes_of(ramp_doubles())));
  expect_conversion_counted([&] { return volren::read_nifti(p); },
                            kConvertDims.count() * sizeof(double), p.string());
}

#endif  // VOLREN_HAVE_NIFTI

}  // namespace
