// Writes the seed corpora of the file-format fuzz targets (fuzz/corpus/{hdf5,tiff,nrrd,nifti})
// with volren's own writers, plus hand-made variants the writers do not produce (other sample
// types, ASCII encoding, scaled NIfTI) and, for each format, files whose headers claim far
// more data than they hold ("claims_*": the readers must refuse them before allocating, which
// the targets' heap bound checks) or name special files for their data; and the seeds of
// fuzz_scene_structure (fuzz/corpus/scene_structure: one seed per kind of structure). Built
// with the fuzz targets; run as
//   build-fuzz/fuzz/make_seeds fuzz/corpus
// The seeds are small on purpose: libFuzzer mutates them byte by byte.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "scene_structure.hpp"
#include "volren/formats.hpp"
#include "volren/volume.hpp"

#if VOLREN_HAVE_HDF5
#include <hdf5.h>
#endif
#if VOLREN_HAVE_TIFF
#include <tiffio.h>
#endif

namespace fs = std::filesystem;

namespace {

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// `p` with the first `from` replaced by `to`.
void patch(const fs::path& p, const std::string& from, const std::string& to) {
  std::string bytes = read_bytes(p);
  const std::size_t at = bytes.find(from);
  if (at == std::string::npos) {
    std::fprintf(stderr, "make_seeds: %s lacks the text to patch\n", p.string().c_str());
    std::exit(1);
  }
  bytes.replace(at, from.size(), to);
  write_bytes(p, bytes);
}

template <class T>
volren::Volume ramp(volren::Dims d, T step) {
  std::vector<T> v(d.count());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<T>(static_cast<T>(i) * step);
  return volren::Volume::from_vector<T>(d, std::move(v));
}

// NIfTI-1 single file (.nii): 348-byte header, 4 extension bytes, samples.
std::string nifti1(std::int16_t datatype, std::int16_t bitpix, const std::int16_t dims[3],
                   const std::string& data, float slope, float inter, std::int16_t units) {
  std::string h(352, '\0');
  auto i32 = [&](std::size_t at, std::int32_t v) { std::memcpy(&h[at], &v, 4); };
  auto i16 = [&](std::size_t at, std::int16_t v) { std::memcpy(&h[at], &v, 2); };
  auto f32 = [&](std::size_t at, float v) { std::memcpy(&h[at], &v, 4); };
  i32(0, 348);
  const std::int16_t dim[8] = {3, dims[0], dims[1], dims[2], 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) i16(40 + 2 * i, dim[i]);
  i16(70, datatype);
  i16(72, bitpix);
  const float pixdim[4] = {1.0f, 0.5f, 0.25f, 2.0f};
  for (int i = 0; i < 4; ++i) f32(76 + 4 * i, pixdim[i]);
  f32(108, 352.0f);  // vox_offset
  f32(112, slope);
  f32(116, inter);
  h[123] = static_cast<char>(units);  // xyzt_units
  std::memcpy(&h[344], "n+1\0", 4);
  return h + data;
}

// Knobs (scene_structure.hpp) and material for fuzz_scene_structure; knobs not named are 0.
void scene_structure_seeds(const fs::path& d) {
  using namespace volren::fuzz;
  fs::create_directories(d);
  struct Setting {
    Knob knob;
    unsigned value;
  };
  const auto seed = [&](const char* name, std::initializer_list<Setting> knobs,
                        const std::string& material) {
    std::string bytes(kKnobs, '\0');
    for (const Setting& s : knobs) bytes[s.knob] = static_cast<char>(s.value);
    write_bytes(d / name, bytes + material);
  };
  seed("plain_render", {{kFlags, kRender}}, "");
  seed("deep_inline_mask", {{kMaskDepth, 200}}, "");
  seed("mask_chain", {{kMaskChainLog2, 15}}, "");
  seed("valid_mask_chain", {{kMaskChainLog2, 2}, {kFlags, kRender}}, "");
  seed("deep_variant", {{kVariantDepth, 150}}, "");
  seed("variant_at_the_limit", {{kVariantDepth, 60}}, "");
  seed("deep_arrays", {{kArrayDepth, 250}}, "");
  seed("many_lights", {{kLightsLog2, 16}}, "");
  seed("many_volumes_unknown_reference", {{kVolumesLog2, 14}, {kStringPlace, kEmissionReference}},
       "");
  seed("long_reference", {{kStringLog2, 22}, {kStringPlace, kEmissionReference}}, "x");
  seed("escapes_in_a_key", {{kStringLog2, 4}, {kStringKind, 2}, {kStringPlace, kUnknownKey}}, "");
  seed("raw_bytes_volume_name", {{kStringLog2, 6}, {kStringKind, 1}, {kStringPlace, kVolumeName}},
       "\x1b[2J\xff\x9b\x7f\xc2\x9b");
  seed("c1_backend", {{kStringLog2, 5}, {kStringKind, 3}, {kStringPlace, kBackend}}, "");
  seed("long_file_name", {{kStringLog2, 13}, {kStringPlace, kRawFileName}}, "f");
  seed("dataset_name", {{kStringLog2, 10}, {kStringPlace, kDataset}, {kStringKind, 3}}, "");
  seed("variant_name", {{kStringLog2, 7}, {kStringPlace, kVariantName}, {kStringKind, 1}},
       "\x1b]0;t\x07");
  seed("mask_name", {{kStringLog2, 3}, {kStringPlace, kMaskName}, {kFlags, kRender}}, "m");
  seed("deep_duplicate", {{kDuplicateDepth, 40}}, "");
  seed("nan_voxels", {{kFlags, kNanEmission | kGradient | kNanMask}}, "");
  seed("nan_voxels_allowed",
       {{kFlags, kNanEmission | kGradient | kNanMask | kAllowNonfinite | kRender}}, "");
  seed("turned_mirror_stereo", {{kFlags, kTurnedMirror | kStereo}}, "");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  const volren::Vec3 spacing{0.5f, 1.0f, 2.0f};
  const volren::Volume u8 = ramp<std::uint8_t>({4, 3, 2}, 10);
  const volren::Volume u16 = ramp<std::uint16_t>({3, 3, 1}, 7000);
  const volren::Volume f32 = ramp<float>({2, 2, 2}, 0.25f);
  // Names without extensions: .gitignore keeps *.h5 and friends out of the repository.
  if (volren::have_hdf5()) {
    const fs::path d = root / "hdf5";
    fs::create_directories(d);
    volren::write_hdf5(d / "u8_spacing", "/volume", u8, &spacing);
    volren::write_hdf5(d / "two_groups",
                       std::vector<volren::Hdf5Dataset>{{"/anatomy/average_brain", f32, spacing},
                                                        {"/expression/3A10", u16, {}}});
#if VOLREN_HAVE_HDF5
    // One gzip chunk written, then the extent made 256 times larger: the chunks hold ~100 bytes
    // of a dataset claiming 1 MiB. And a contiguous dataset that was never written.
    {
      const hsize_t dims[3] = {1, 64, 64}, max[3] = {H5S_UNLIMITED, 64, 64};
      const hid_t f = H5Fcreate((d / "claims_sparse_chunks").string().c_str(), H5F_ACC_TRUNC,
                                H5P_DEFAULT, H5P_DEFAULT);
      const hid_t space = H5Screate_simple(3, dims, max);
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      H5Pset_chunk(dcpl, 3, dims);
      H5Pset_deflate(dcpl, 9);
      const hid_t ds = H5Dcreate2(f, "/v", H5T_STD_U8LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
      std::vector<std::uint8_t> zeros(64 * 64, 0);
      H5Dwrite(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
      const hsize_t bigger[3] = {256, 64, 64};
      H5Dset_extent(ds, bigger);
      H5Dclose(ds);
      H5Pclose(dcpl);
      H5Sclose(space);
      H5Fclose(f);
    }
    {
      const hsize_t dims[3] = {64, 64, 64};
      const hid_t f = H5Fcreate((d / "claims_unwritten").string().c_str(), H5F_ACC_TRUNC,
                                H5P_DEFAULT, H5P_DEFAULT);
      const hid_t space = H5Screate_simple(3, dims, nullptr);
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_LATE);
      const hid_t ds = H5Dcreate2(f, "/v", H5T_IEEE_F32LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
      H5Dclose(ds);
      H5Pclose(dcpl);
      H5Sclose(space);
      H5Fclose(f);
    }
#endif
  }
  if (volren::have_tiff()) {
    const fs::path d = root / "tiff";
    fs::create_directories(d);
    volren::write_tiff_stack(d / "u8_spacing", u8, &spacing);
    volren::write_tiff_stack(d / "u16", u16);
    volren::write_tiff_stack(d / "f32", f32);
#if VOLREN_HAVE_TIFF
    const auto page = [](TIFF* t, std::uint32_t w, std::uint32_t h, std::uint16_t compression) {
      TIFFSetField(t, TIFFTAG_IMAGEWIDTH, w);
      TIFFSetField(t, TIFFTAG_IMAGELENGTH, h);
      TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(8));
      TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, static_cast<std::uint16_t>(1));
      TIFFSetField(t, TIFFTAG_PHOTOMETRIC, static_cast<std::uint16_t>(PHOTOMETRIC_MINISBLACK));
      TIFFSetField(t, TIFFTAG_COMPRESSION, compression);
      TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, h);
    };
    // A 4000 x 4000 deflate page whose strip is 8 bytes of a deflate stream.
    if (TIFF* t = TIFFOpen((d / "claims_deflate_page").string().c_str(), "w")) {
      page(t, 4000, 4000, COMPRESSION_ADOBE_DEFLATE);
      char strip[] = "\x78\x9c\x63\x60\x00\x00\x00\x02";
      TIFFWriteRawStrip(t, 0, strip, 8);
      TIFFWriteDirectory(t);
      TIFFClose(t);
    }
    // An uncompressed 4000 x 4000 page with an 8-byte strip, and two 16 x 16 pages whose
    // first strip is 64 bytes long (libtiff would read the page from what follows).
    if (TIFF* t = TIFFOpen((d / "claims_raw_page").string().c_str(), "w")) {
      page(t, 4000, 4000, COMPRESSION_NONE);
      char strip[8] = {1, 2, 3, 4, 5, 6, 7, 8};
      TIFFWriteRawStrip(t, 0, strip, 8);
      TIFFWriteDirectory(t);
      TIFFClose(t);
    }
    if (TIFF* t = TIFFOpen((d / "claims_short_strip").string().c_str(), "w")) {
      std::string bytes(256, '\x11');
      page(t, 16, 16, COMPRESSION_NONE);
      TIFFWriteRawStrip(t, 0, bytes.data(), 64);
      TIFFWriteDirectory(t);
      page(t, 16, 16, COMPRESSION_NONE);
      TIFFWriteRawStrip(t, 0, bytes.data(), 256);
      TIFFWriteDirectory(t);
      TIFFClose(t);
    }
#endif
  }
  if (volren::have_nrrd()) {
    const fs::path d = root / "nrrd";
    fs::create_directories(d);
    volren::write_nrrd(d / "u8_spacing", u8, &spacing);
    volren::write_nrrd(d / "f32_gzip", f32, nullptr, true);
    volren::write_nrrd(d / "u16", u16);
    write_bytes(d / "short_ascii",
                "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 1\nspacings: 1 2 3\n"
                "encoding: ascii\n\n1 -2 3 400\n");
    write_bytes(d / "double_2d_big_endian",
                std::string("NRRD0004\ntype: double\ndimension: 2\nsizes: 1 1\nendian: big\n"
                            "encoding: raw\n\n") +
                    std::string("\x3f\xf0\0\0\0\0\0\0", 8));
    write_bytes(d / "claims_raw",
                "NRRD0004\ntype: float\ndimension: 3\nsizes: 4000 4000 4000\nendian: little\n"
                "encoding: raw\n\n1234");
    // 64 x 64 x 4 zeros in gzip, the header then claiming 4096 slices (16 MiB).
    volren::write_nrrd(d / "claims_gzip",
                       volren::Volume::zeros({64, 64, 4}, volren::SampleType::uint8), nullptr,
                       true);
    patch(d / "claims_gzip", "sizes: 64 64 4\n", "sizes: 64 64 4096\n");
    write_bytes(d / "claims_ascii",
                "NRRD0004\ntype: short\ndimension: 3\nsizes: 100 100 100\nencoding: ascii\n\n1 2 "
                "3 4\n");
    write_bytes(d / "raw_bytes_after_data",
                "NRRD0004\ntype: uchar\ndimension: 1\nsizes: 4\nencoding: raw\n\nabcdefgh");
    // Detached headers naming a device and standard input: refused, not read.
    write_bytes(d / "detached_dev_zero",
                "NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1048576\nencoding: raw\n"
                "data file: /dev/zero\n");
    write_bytes(d / "detached_stdin",
                "NRRD0004\ntype: uchar\ndimension: 1\nsizes: 16\nencoding: raw\ndata file: -\n");
  }
  if (volren::have_nifti()) {
    const fs::path d = root / "nifti";
    fs::create_directories(d);
    const std::int16_t dims[3] = {4, 3, 2};
    std::string u8_data(24, '\0');
    for (int i = 0; i < 24; ++i) u8_data[i] = static_cast<char>(i * 10);
    write_bytes(d / "u8_mm", nifti1(2, 8, dims, u8_data, 0.0f, 0.0f, 2));
    std::string i16_data(48, '\0');
    for (int i = 0; i < 24; ++i) {
      const std::int16_t v = static_cast<std::int16_t>(i * 100 - 1000);
      std::memcpy(&i16_data[2 * i], &v, 2);
    }
    write_bytes(d / "i16_scaled_um", nifti1(4, 16, dims, i16_data, 0.5f, 10.0f, 3));
    std::string f32_data(96, '\0');
    for (int i = 0; i < 24; ++i) {
      const float v = 0.125f * i;
      std::memcpy(&f32_data[4 * i], &v, 4);
    }
    write_bytes(d / "f32", nifti1(16, 32, dims, f32_data, 1.0f, 0.0f, 0));
    // 256^3 uint8 claimed, 24 bytes there; dims and offsets libnifti2 would repair.
    const std::int16_t huge[3] = {256, 256, 256};
    write_bytes(d / "claims_data", nifti1(2, 8, huge, u8_data, 0.0f, 0.0f, 2));
    std::string bad_dims = nifti1(2, 8, dims, u8_data, 0.0f, 0.0f, 2);
    bad_dims[42] = static_cast<char>(0xfd);  // dim[1] = -3 (little-endian int16)
    bad_dims[43] = static_cast<char>(0xff);
    write_bytes(d / "bad_dim", bad_dims);
    std::string bad_offset = nifti1(2, 8, dims, u8_data, 0.0f, 0.0f, 2);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&bad_offset[108], &nan, 4);  // vox_offset NaN
    std::memcpy(&bad_offset[80], &nan, 4);   // pixdim[1] NaN
    write_bytes(d / "bad_offset_and_pixdim", bad_offset);
  }
  scene_structure_seeds(root / "scene_structure");
  return 0;
}
