// HDF5: volren's writer checked through the HDF5 C API and h5dump, files written through the
// C API (gzip-chunked, big-endian, other types) and by h5repack read back, and every error.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "support/scratch_dir.hpp"
#include "test_formats_common.hpp"
#include "volren/formats.hpp"

#if VOLREN_HAVE_HDF5
#include <hdf5.h>
#endif

namespace {

namespace fs = std::filesystem;
using volren::Dims;
using volren::ErrorCategory;
using volren::SampleType;
using volren::Vec3;
using volren::Volume;
using volren::test::code;
using volren::test::coded_volume;
using volren::test::expect_coded;
using volren::test::expect_error;
using volren::test::ScratchDir;

#if VOLREN_HAVE_HDF5

constexpr Dims kDims{4, 3, 2};

// Writes `data` (C order, shape `shape`) as dataset `name` through the C API, optionally
// gzip-compressed in chunks, with element_size_um (z, y, x) as doubles when given.
void c_api_write(const fs::path& path, const char* name, hid_t file_type, hid_t memory_type,
                 const std::vector<hsize_t>& shape, const void* data,
                 const std::vector<hsize_t>& chunk = {}, const double* zyx = nullptr,
                 bool create = true) {
  const hid_t file = create ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)
                            : H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t space = H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr);
  const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
  if (!chunk.empty()) {
    ASSERT_GE(H5Pset_chunk(props, static_cast<int>(chunk.size()), chunk.data()), 0);
    ASSERT_GE(H5Pset_deflate(props, 6), 0);
  }
  const hid_t links = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(links, 1);
  const hid_t ds = H5Dcreate2(file, name, file_type, space, links, props, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  ASSERT_GE(H5Dwrite(ds, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
  if (zyx != nullptr) {
    const hsize_t three = 3;
    const hid_t aspace = H5Screate_simple(1, &three, nullptr);
    const hid_t attr =
        H5Acreate2(ds, "element_size_um", H5T_IEEE_F64LE, aspace, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(H5Awrite(attr, H5T_NATIVE_DOUBLE, zyx), 0);
    H5Aclose(attr);
    H5Sclose(aspace);
  }
  H5Dclose(ds);
  H5Pclose(links);
  H5Pclose(props);
  H5Sclose(space);
  ASSERT_GE(H5Fclose(file), 0);
}

// Coded values in C order for shape (nz, ny, nx): element [k][j][i] = code(i, j, k) + offset.
template <class T>
std::vector<T> coded_c_order(Dims d, double offset = 0.0) {
  std::vector<T> v;
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) v.push_back(static_cast<T>(code(i, j, k) + offset));
  return v;
}

TEST(FormatsHdf5, WriterLayoutCheckedThroughCApi) {
  ScratchDir dir;
  const fs::path p = dir / "v.h5";
  const Vec3 spacing{0.5f, 2.0f, 3.0f};
  volren::write_hdf5(p, "/group/sub/v", coded_volume<float>(kDims, 0.25), &spacing);

  const hid_t file = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t ds = H5Dopen2(file, "/group/sub/v", H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  const hid_t space = H5Dget_space(ds);
  hsize_t shape[3] = {};
  ASSERT_EQ(H5Sget_simple_extent_ndims(space), 3);
  H5Sget_simple_extent_dims(space, shape, nullptr);
  EXPECT_EQ(shape[0], kDims.z);
  EXPECT_EQ(shape[1], kDims.y);
  EXPECT_EQ(shape[2], kDims.x);
  const hid_t type = H5Dget_type(ds);
  EXPECT_GT(H5Tequal(type, H5T_IEEE_F32LE), 0);
  std::vector<float> data(kDims.count());
  ASSERT_GE(H5Dread(ds, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
  EXPECT_EQ(data, coded_c_order<float>(kDims, 0.25));
  const hid_t attr = H5Aopen(ds, "element_size_um", H5P_DEFAULT);
  ASSERT_GE(attr, 0);
  double zyx[3] = {};
  ASSERT_GE(H5Aread(attr, H5T_NATIVE_DOUBLE, zyx), 0);
  EXPECT_EQ(zyx[0], 3.0);
  EXPECT_EQ(zyx[1], 2.0);
  EXPECT_EQ(zyx[2], 0.5);
  H5Aclose(attr);
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(ds);
  H5Fclose(file);
}

TEST(FormatsHdf5, OwnWriterRoundTripsEachKeptType) {
  ScratchDir dir;
  const fs::path p = dir / "types.h5";
  const Vec3 spacing{1.5f, 0.75f, 4.0f};
  volren::write_hdf5(p, {{"/f", coded_volume<float>(kDims, 0.5), spacing},
                         {"/u16", coded_volume<std::uint16_t>(kDims, 60000), std::nullopt},
                         {"/nested/u8", coded_volume<std::uint8_t>(kDims, 7), spacing}});
  EXPECT_EQ(volren::list_hdf5_datasets(p), (std::vector<std::string>{"/f", "/nested/u8", "/u16"}));

  const volren::LoadedVolume f = volren::read_hdf5(p, "/f");
  expect_coded<float>(f.volume, kDims, 0.5);
  EXPECT_EQ(f.spacing, spacing);
  EXPECT_TRUE(f.spacing_from_file);
  EXPECT_EQ(f.stored_type, "float32");
  EXPECT_TRUE(f.warnings.empty());

  const volren::LoadedVolume u16 = volren::read_hdf5(p, "u16");  // leading '/' optional
  expect_coded<std::uint16_t>(u16.volume, kDims, 60000);
  EXPECT_EQ(u16.spacing, (Vec3{1, 1, 1}));
  EXPECT_FALSE(u16.spacing_from_file);

  const volren::LoadedVolume u8 = volren::read_hdf5(p, "/nested/u8");
  expect_coded<std::uint8_t>(u8.volume, kDims, 7);
  EXPECT_EQ(u8.spacing, spacing);
  EXPECT_EQ(volren::read_hdf5_attribute(p, "/nested/u8", "element_size_um"),
            (std::vector<double>{4.0, 0.75, 1.5}));
}

TEST(FormatsHdf5, AddsToAndReplacesInAnExistingFile) {
  ScratchDir dir;
  const fs::path p = dir / "add.h5";
  volren::write_hdf5(p, "/a", coded_volume<float>(kDims, 1));
  volren::write_hdf5(p, "/b/c", coded_volume<std::uint8_t>(kDims, 2));
  volren::write_hdf5(p, "/a", coded_volume<float>(kDims, 3));  // replaces /a
  EXPECT_EQ(volren::list_hdf5_datasets(p), (std::vector<std::string>{"/a", "/b/c"}));
  expect_coded<float>(volren::read_hdf5(p, "/a").volume, kDims, 3);
  expect_coded<std::uint8_t>(volren::read_hdf5(p, "/b/c").volume, kDims, 2);
  EXPECT_EQ(volren::test::file_names(dir.path()), (std::vector<std::string>{"add.h5"}));
}

TEST(FormatsHdf5, ReadsGzipChunkedBigEndianAndDoubleAttribute) {
  ScratchDir dir;
  const fs::path p = dir / "chunked.h5";
  const Dims d{7, 3, 5};  // chunks of (2, 3, 4) in (z, y, x) leave partial chunks
  const std::vector<float> f = coded_c_order<float>(d, -0.5);
  const double zyx[3] = {3.0, 2.0, 0.5};
  c_api_write(p, "/anatomy/average_brain", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {d.z, d.y, d.x},
              f.data(), {2, 3, 4}, zyx);
  const std::vector<std::uint16_t> u = coded_c_order<std::uint16_t>(d, 1000);
  c_api_write(p, "/expression/3A10", H5T_STD_U16BE, H5T_NATIVE_UINT16, {d.z, d.y, d.x}, u.data(),
              {5, 1, 7}, nullptr, false);

  const volren::LoadedVolume a = volren::read_hdf5(p, "/anatomy/average_brain");
  std::vector<float> want(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i)
        want[i + d.x * (j + d.y * k)] = static_cast<float>(code(i, j, k) - 0.5);
  ASSERT_EQ(a.volume.dims(), d);
  EXPECT_TRUE(std::equal(want.begin(), want.end(), a.volume.view<float>().begin()));
  EXPECT_EQ(a.spacing, (Vec3{0.5f, 2.0f, 3.0f}));

  const volren::LoadedVolume e = volren::read_hdf5(p, "/expression/3A10");
  ASSERT_EQ(e.volume.type(), SampleType::uint16);
  ASSERT_EQ(e.volume.dims(), d);
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i)
        ASSERT_EQ(e.volume.view<std::uint16_t>()[i + d.x * (j + d.y * k)], code(i, j, k) + 1000);
  EXPECT_TRUE(e.warnings.empty());
}

TEST(FormatsHdf5, OtherTypesConvertToFloatWithWarning) {
  ScratchDir dir;
  const fs::path p = dir / "types.h5";
  const std::vector<std::int16_t> s16 = coded_c_order<std::int16_t>(kDims, -100);
  const std::vector<double> f64 = coded_c_order<double>(kDims, 0.125);
  const std::vector<std::int32_t> s32 = coded_c_order<std::int32_t>(kDims, -70000);
  c_api_write(p, "/s16", H5T_STD_I16LE, H5T_NATIVE_INT16, {kDims.z, kDims.y, kDims.x}, s16.data());
  c_api_write(p, "/f64", H5T_IEEE_F64BE, H5T_NATIVE_DOUBLE, {kDims.z, kDims.y, kDims.x}, f64.data(),
              {}, nullptr, false);
  c_api_write(p, "/s32", H5T_STD_I32LE, H5T_NATIVE_INT32, {kDims.z, kDims.y, kDims.x}, s32.data(),
              {1, 3, 4}, nullptr, false);
  const struct {
    const char* name;
    const char* type;
    double offset;
  } cases[] = {{"/s16", "int16", -100}, {"/f64", "float64", 0.125}, {"/s32", "int32", -70000}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const volren::LoadedVolume v = volren::read_hdf5(p, c.name);
    expect_coded<float>(v.volume, kDims, c.offset);
    EXPECT_EQ(v.stored_type, c.type);
    ASSERT_EQ(v.warnings.size(), 1u);
    EXPECT_NE(v.warnings[0].find(c.type), std::string::npos) << v.warnings[0];
    EXPECT_NE(v.warnings[0].find(p.string()), std::string::npos) << v.warnings[0];
    EXPECT_NE(v.warnings[0].find("float32"), std::string::npos) << v.warnings[0];
  }
}

TEST(FormatsHdf5, LowerRankDatasetsAreFlatVolumes) {
  ScratchDir dir;
  const fs::path p = dir / "2d.h5";
  const std::vector<float> img = coded_c_order<float>({4, 3, 1});
  c_api_write(p, "/image", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {3, 4}, img.data());
  c_api_write(p, "/leading_one", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {1, 1, 3, 4}, img.data(), {},
              nullptr, false);
  expect_coded<float>(volren::read_hdf5(p, "/image").volume, {4, 3, 1});
  expect_coded<float>(volren::read_hdf5(p, "/leading_one").volume, {4, 3, 1});
}

TEST(FormatsHdf5, H5repackCopyReadsTheSame) {
  const std::string repack = volren::test::find_tool({"h5repack"});
  if (repack.empty()) GTEST_SKIP() << "h5repack (hdf5-tools) is not installed";
  ScratchDir dir;
  const Vec3 spacing{0.25f, 0.5f, 2.0f};
  volren::write_hdf5(dir / "in.h5", "/v", coded_volume<std::uint16_t>(kDims, 5), &spacing);
  const auto r = volren::test::run_tool(
      repack + " -f GZIP=9 -l CHUNK=1x2x3 " + volren::test::shell_quote((dir / "in.h5").string()) +
          " " + volren::test::shell_quote((dir / "out.h5").string()),
      dir / "log.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const volren::LoadedVolume v = volren::read_hdf5(dir / "out.h5", "/v");
  expect_coded<std::uint16_t>(v.volume, kDims, 5);
  EXPECT_EQ(v.spacing, spacing);
}

TEST(FormatsHdf5, H5dumpSeesTheWritersLayout) {
  const std::string h5dump = volren::test::find_tool({"h5dump"});
  if (h5dump.empty()) GTEST_SKIP() << "h5dump (hdf5-tools) is not installed";
  ScratchDir dir;
  const Vec3 spacing{0.5f, 2.0f, 3.0f};
  volren::write_hdf5(dir / "v.h5", "/anatomy/average_brain", coded_volume<std::uint8_t>(kDims),
                     &spacing);
  const auto r = volren::test::run_tool(
      h5dump + " " + volren::test::shell_quote((dir / "v.h5").string()), dir / "dump.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* part :
       {"DATASET \"average_brain\"", "H5T_STD_U8LE", "SIMPLE { ( 2, 3, 4 ) / ( 2, 3, 4 ) }",
        "ATTRIBUTE \"element_size_um\"", "(0): 3, 2, 0.5",
        // first row (k = 0, j = 0) and the last one (k = 1, j = 2): 32 + 16 + i
        "(0,0,0): 0, 1, 2, 3,", "(1,2,0): 48, 49, 50, 51"}) {
    EXPECT_NE(r.output.find(part), std::string::npos) << part << "\n" << r.output;
  }
}

// ---- errors --------------------------------------------------------------------------------

TEST(FormatsHdf5, MissingFileAndNotHdf5) {
  ScratchDir dir;
  expect_error([&] { volren::read_hdf5(dir / "none.h5", "/v"); }, ErrorCategory::io,
               {(dir / "none.h5").string(), "no such file"});
  const fs::path junk = dir.write("junk.h5", "this is not an HDF5 file at all\n");
  expect_error([&] { volren::read_hdf5(junk, "/v"); }, ErrorCategory::io,
               {junk.string(), "not an HDF5 file"});
  expect_error([&] { volren::list_hdf5_datasets(junk); }, ErrorCategory::io, {junk.string()});
}

TEST(FormatsHdf5, MissingDatasetNamesItAndListsTheOthers) {
  ScratchDir dir;
  const fs::path p = dir / "v.h5";
  volren::write_hdf5(p, {{"/anatomy/average_brain", coded_volume<float>(kDims), std::nullopt},
                         {"/expression/3A10", coded_volume<float>(kDims), std::nullopt}});
  expect_error(
      [&] { volren::read_hdf5(p, "/anatomy/other"); }, ErrorCategory::invalid_argument,
      {p.string(), "no dataset \"/anatomy/other\"", "/anatomy/average_brain", "/expression/3A10"});
  expect_error([&] { volren::read_hdf5(p, "/nothing/here"); }, ErrorCategory::invalid_argument,
               {p.string(), "(no \"/nothing\")"});
  expect_error([&] { volren::read_hdf5(p, "/anatomy"); }, ErrorCategory::invalid_argument,
               {p.string(), "\"/anatomy\" is a group"});
  expect_error([&] { volren::read_hdf5(p, ""); }, ErrorCategory::invalid_argument,
               {p.string(), "no dataset name"});
  expect_error([&] { volren::read_hdf5_attribute(p, "/anatomy/average_brain", "nope"); },
               ErrorCategory::invalid_argument, {p.string(), "no attribute \"nope\""});
}

TEST(FormatsHdf5, UnsupportedTypesAndShapes) {
  ScratchDir dir;
  const fs::path p = dir / "odd.h5";
  const hid_t file = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  // A string dataset, a compound dataset and a scalar.
  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, 8);
  const hsize_t two = 2;
  const hid_t space2 = H5Screate_simple(1, &two, nullptr);
  const char text[16] = "abcdefghijklmno";
  const hid_t ds1 = H5Dcreate2(file, "/text", str, space2, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds1, str, H5S_ALL, H5S_ALL, H5P_DEFAULT, text);
  const hid_t compound = H5Tcreate(H5T_COMPOUND, 8);
  H5Tinsert(compound, "a", 0, H5T_NATIVE_FLOAT);
  H5Tinsert(compound, "b", 4, H5T_NATIVE_FLOAT);
  const hid_t ds2 =
      H5Dcreate2(file, "/pairs", compound, space2, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t ds3 =
      H5Dcreate2(file, "/scalar", H5T_IEEE_F32LE, scalar, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t four_d[4] = {2, 2, 3, 4};
  const hid_t space4 = H5Screate_simple(4, four_d, nullptr);
  const hid_t ds4 =
      H5Dcreate2(file, "/four_d", H5T_IEEE_F32LE, space4, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (hid_t id : {ds1, ds2, ds3, ds4}) H5Dclose(id);
  for (hid_t id : {space2, scalar, space4}) H5Sclose(id);
  H5Tclose(str);
  H5Tclose(compound);
  ASSERT_GE(H5Fclose(file), 0);

  expect_error([&] { volren::read_hdf5(p, "/text"); }, ErrorCategory::unsupported,
               {p.string(), "\"/text\"", "string"});
  expect_error([&] { volren::read_hdf5(p, "/pairs"); }, ErrorCategory::unsupported,
               {p.string(), "compound"});
  expect_error([&] { volren::read_hdf5(p, "/scalar"); }, ErrorCategory::unsupported,
               {p.string(), "scalar"});
  expect_error([&] { volren::read_hdf5(p, "/four_d"); }, ErrorCategory::invalid_argument,
               {p.string(), "(2, 2, 3, 4)", "\"index\": [0..1]"});
}

TEST(FormatsHdf5, TruncatedFileIsAnErrorNotACrash) {
  ScratchDir dir;
  const fs::path p = dir / "cut.h5";
  volren::write_hdf5(p, "/v", coded_volume<float>({10, 10, 10}));
  const auto size = fs::file_size(p);
  for (std::uintmax_t keep : {size - 1000, size / 2, std::uintmax_t{600}, std::uintmax_t{100}}) {
    SCOPED_TRACE(keep);
    fs::copy_file(p, dir / "short.h5", fs::copy_options::overwrite_existing);
    volren::test::truncate_file(dir / "short.h5", keep);
    expect_error([&] { volren::read_hdf5(dir / "short.h5", "/v"); }, ErrorCategory::io,
                 {(dir / "short.h5").string()});
  }
}

TEST(FormatsHdf5, BadAttributeFallsBackToUnitSpacingWithWarning) {
  ScratchDir dir;
  const fs::path p = dir / "attr.h5";
  const std::vector<float> f = coded_c_order<float>(kDims);
  const double bad[3] = {1.0, -2.0, 0.5};
  c_api_write(p, "/v", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {kDims.z, kDims.y, kDims.x}, f.data(), {},
              bad);
  const volren::LoadedVolume v = volren::read_hdf5(p, "/v");
  EXPECT_EQ(v.spacing, (Vec3{1, 1, 1}));
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_NE(v.warnings[0].find("element_size_um"), std::string::npos) << v.warnings[0];
}

TEST(FormatsHdf5, FailedWriteKeepsTheOldFile) {
  ScratchDir dir;
  const fs::path p = dir / "keep.h5";
  volren::write_hdf5(p, "/v", coded_volume<float>(kDims, 9));
  const Vec3 bad{1.0f, 0.0f, 1.0f};
  expect_error([&] { volren::write_hdf5(p, "/w", coded_volume<float>(kDims), &bad); },
               ErrorCategory::invalid_argument, {p.string(), "spacing"});
  expect_error([&] { volren::write_hdf5(p, "/a//b", coded_volume<float>(kDims)); },
               ErrorCategory::invalid_argument, {p.string(), "empty path component"});
  EXPECT_EQ(volren::list_hdf5_datasets(p), (std::vector<std::string>{"/v"}));
  expect_coded<float>(volren::read_hdf5(p, "/v").volume, kDims, 9);
  EXPECT_EQ(volren::test::file_names(dir.path()), (std::vector<std::string>{"keep.h5"}));
  expect_error(
      [&] { volren::write_hdf5(dir / "no_dir" / "x.h5", "/v", coded_volume<float>(kDims)); },
      ErrorCategory::io, {"no_dir"});
}

#else

TEST(FormatsHdf5, UnavailableBuildsSayWhy) {
  EXPECT_FALSE(volren::have_hdf5());
  expect_error([] { volren::read_hdf5("x.h5", "/v"); }, ErrorCategory::unsupported,
               {"x.h5", "without HDF5"});
}

#endif

}  // namespace
