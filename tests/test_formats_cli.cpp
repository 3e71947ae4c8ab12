// `volren phantom OUT.h5`, `volren info` and `volren lut` run as separate processes: the files
// they write are checked against the generator and the closed-form HG table (SPEC §7), and
// their reports against values computed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/scratch_dir.hpp"
#include "test_formats_common.hpp"
#include "volren/formats.hpp"
#include "volren/illumination.hpp"
#include "volren/io.hpp"
#include "volren/phantom.hpp"

namespace {

namespace fs = std::filesystem;
using volren::Dims;
using volren::Vec3;
using volren::Volume;
using volren::test::ScratchDir;
using volren::test::shell_quote;

TEST(VolumeFileFormat, ExtensionsInAnyCaseAndNothingElse) {
  using volren::VolumeFileFormat;
  using volren::volume_file_format;
  EXPECT_EQ(volume_file_format("a/b.h5"), VolumeFileFormat::hdf5);
  EXPECT_EQ(volume_file_format("B.HDF5"), VolumeFileFormat::hdf5);
  EXPECT_EQ(volume_file_format("x.he5"), VolumeFileFormat::hdf5);
  EXPECT_EQ(volume_file_format("x.hdf"), VolumeFileFormat::hdf5);
  EXPECT_EQ(volume_file_format("stack.TIF"), VolumeFileFormat::tiff);
  EXPECT_EQ(volume_file_format("stack.tiff"), VolumeFileFormat::tiff);
  EXPECT_EQ(volume_file_format("v.nrrd"), VolumeFileFormat::nrrd);
  EXPECT_EQ(volume_file_format("v.nhdr"), VolumeFileFormat::nrrd);
  EXPECT_EQ(volume_file_format("m.nii"), VolumeFileFormat::nifti);
  EXPECT_EQ(volume_file_format("m.Nii.Gz"), VolumeFileFormat::nifti);
  EXPECT_EQ(volume_file_format("m.hdr"), VolumeFileFormat::nifti);
  EXPECT_EQ(volume_file_format("d.raw"), VolumeFileFormat::raw);
  EXPECT_EQ(volume_file_format("d.gz"), VolumeFileFormat::unknown);
  EXPECT_EQ(volume_file_format("h5"), VolumeFileFormat::unknown);
  EXPECT_EQ(volume_file_format("notes.h5.txt"), VolumeFileFormat::unknown);
  EXPECT_EQ(volume_file_format(""), VolumeFileFormat::unknown);
}

#if defined(VOLREN_CLI_PATH)

using volren::test::CliRun;
using volren::test::run_cli;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string g6(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string range_of(const Volume& v) {
  const auto data = v.view<float>();
  const auto [lo, hi] = std::minmax_element(data.begin(), data.end());
  return "range [" + g6(*lo) + ", " + g6(*hi) + "]";
}

TEST(FormatsCli, PhantomAsHdf5HoldsBothChannelsAndTheAttribute) {
  if (!volren::have_hdf5()) GTEST_SKIP() << "HDF5 not in this build";
  ScratchDir dir;
  const fs::path h5 = dir / "zebrafish.h5";
  const CliRun r = run_cli(dir, "phantom " + shell_quote(h5.string()) + " --size 16 10 8 --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(volren::test::file_names(dir.path()), (std::vector<std::string>{"zebrafish.h5"}));
  EXPECT_EQ(volren::list_hdf5_datasets(h5),
            (std::vector<std::string>{"/anatomy/average_brain", "/expression/3A10"}));

  volren::PhantomOptions options;
  options.dims = {16, 10, 8};
  options.seed = 3;
  const volren::Phantom want = volren::make_phantom(options);
  const Vec3 s = want.element_size_um;
  for (const char* name : {"/anatomy/average_brain", "/expression/3A10"}) {
    SCOPED_TRACE(name);
    const volren::LoadedVolume got = volren::read_hdf5(h5, name);
    const Volume& expected =
        std::string(name) == "/expression/3A10" ? want.expression : want.anatomy;
    ASSERT_EQ(got.volume.dims(), (Dims{16, 10, 8}));
    ASSERT_EQ(got.volume.type(), expected.type());
    EXPECT_TRUE(std::equal(got.volume.view<float>().begin(), got.volume.view<float>().end(),
                           expected.view<float>().begin()));
    EXPECT_EQ(volren::read_hdf5_attribute(h5, name, "element_size_um"),
              (std::vector<double>{s.z, s.y, s.x}));
  }

  // `info` reports what was written; the ranges are computed here from the generator's data.
  const CliRun info = run_cli(dir, "info " + shell_quote(h5.string()));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_TRUE(contains(info.out, "HDF5, 2 datasets")) << info.out;
  EXPECT_TRUE(contains(info.out,
                       "/anatomy/average_brain: dims 16 x 10 x 8 (x, y, z), float32, "
                       "spacing " +
                           g6(s.x) + " " + g6(s.y) + " " + g6(s.z) +
                           " (x, y, z; element_size_um), " + range_of(want.anatomy)))
      << info.out;
  EXPECT_TRUE(contains(info.out, "/expression/3A10: dims 16 x 10 x 8 (x, y, z), float32, ") &&
              contains(info.out, range_of(want.expression)))
      << info.out;
  const CliRun one =
      run_cli(dir, "info " + shell_quote(h5.string()) + " --dataset /expression/3A10");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_TRUE(contains(one.out, "HDF5, 1 dataset\n")) << one.out;
  EXPECT_FALSE(contains(one.out, "average_brain")) << one.out;
}

TEST(FormatsCli, PhantomRawModeStillWritesRawFiles) {
  ScratchDir dir;
  const CliRun r = run_cli(dir, "phantom " + shell_quote((dir / "ph").string()) + " --size 8 6 4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "ph_anatomy.raw"));
  EXPECT_TRUE(fs::exists(dir / "ph_expression.raw"));
  EXPECT_TRUE(fs::exists(dir / "ph.json"));
  EXPECT_EQ(fs::file_size(dir / "ph_anatomy.raw"), 8u * 6 * 4 * 4);
}

TEST(FormatsCli, InfoForEachFormatAndItsErrors) {
  ScratchDir dir;
  const Volume u16 = volren::test::coded_volume<std::uint16_t>({5, 3, 4}, 1000);
  const Vec3 spacing{0.5f, 0.25f, 2.0f};
  if (volren::have_tiff()) {
    volren::write_tiff_stack(dir / "s.tif", u16, &spacing);
    const CliRun r = run_cli(dir, "info " + shell_quote((dir / "s.tif").string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // code(i, j, k) = i + 8j + 32k over 5 x 3 x 4: 0 .. 4 + 16 + 96.
    EXPECT_TRUE(contains(r.out,
                         "TIFF stack\n  dims 5 x 3 x 4 (x, y, z), uint16, spacing 0.5 0.25 "
                         "2 (x, y, z; resolution tags, ImageJ spacing), range [1000, 1116]"))
        << r.out;
    // 60 values: the 0.5th and 99.5th percentile ranks floor(0.005 * 59) = 0 and
    // ceil(0.995 * 59) = 59 are the smallest and the largest.
    EXPECT_TRUE(contains(r.out, "range [1000, 1116], auto window [1000, 1116]\n")) << r.out;
  }
  if (volren::have_nrrd()) {
    volren::write_nrrd(dir / "v.nrrd", u16);
    const CliRun r = run_cli(dir, "info " + shell_quote((dir / "v.nrrd").string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(contains(r.out,
                         "NRRD\n  dims 5 x 3 x 4 (x, y, z), uint16, spacing 1 1 1 (x, y, z; "
                         "not in the file), range [1000, 1116]"))
        << r.out;
  }
  if (volren::have_hdf5()) {
    volren::write_hdf5(dir / "v.h5", "/v", u16);
    const CliRun r = run_cli(dir, "info " + shell_quote((dir / "v.h5").string()) + " --dataset /w");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(contains(r.err, "no dataset \"/w\"")) << r.err;
  }
  if (volren::have_nifti()) {
    const CliRun missing = run_cli(dir, "info " + shell_quote((dir / "none.nii").string()));
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_TRUE(contains(missing.err, (dir / "none.nii").string() + ": no such file"))
        << missing.err;
  }
  const CliRun unknown = run_cli(dir, "info " + shell_quote((dir / "v.xyz").string()));
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(contains(unknown.err, "unknown file type")) << unknown.err;
}

// HG value at table entry (a, b, c) of the original convention, from SPEC §7 in double.
double hg_entry(int n, double g, int a, int b, int c) {
  const double pi = std::numbers::pi;
  const double al = a * pi / n, be = b * pi / n, ga = c * pi / n;
  // lo' = Rx(ga) (sin al, 0, cos al) = (sin al, -sin ga cos al, cos ga cos al); li = (sin be, 0,
  // cos be)
  const double cos_theta = std::sin(al) * std::sin(be) + std::cos(ga) * std::cos(al) * std::cos(be);
  return (1.0 / (4.0 * pi)) * (1.0 - g * g) / std::pow(1.0 + g * g - 2.0 * g * cos_theta, 1.5);
}

void expect_hg_table(const Volume& v, int n, double g) {
  ASSERT_EQ(v.dims(), (Dims{static_cast<std::size_t>(n), static_cast<std::size_t>(n),
                            static_cast<std::size_t>(n)}));
  const auto data = v.view<float>();
  for (int c = 0; c < n; ++c)
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const double want = hg_entry(n, g, a, b, c);
        ASSERT_NEAR(data[c * n * n + a * n + b], want, 1e-5 * want) << a << " " << b << " " << c;
      }
}

TEST(FormatsCli, LutWritesTheHgTableByExtension) {
  ScratchDir dir;
  std::vector<std::string> outs = {"hg.raw"};
  if (volren::have_hdf5()) outs.push_back("hg.h5");
  if (volren::have_nrrd()) outs.push_back("hg.nrrd");
  for (const std::string& name : outs) {
    SCOPED_TRACE(name);
    const CliRun r =
        run_cli(dir, "lut " + shell_quote((dir / name).string()) + " --size 6 --g 0.5");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Volume table = Volume::constant(0.0f);
    if (name == "hg.raw") {
      table = volren::read_raw(dir / name, {6, 6, 6}, volren::SampleType::float32);
    } else if (name == "hg.h5") {
      table = volren::read_hdf5(dir / name, "/henyey_greenstein").volume;
    } else {
      table = volren::read_nrrd(dir / name).volume;
    }
    expect_hg_table(table, 6, 0.5);
  }
  // The physical convention is a different table.
  const CliRun p = run_cli(dir, "lut " + shell_quote((dir / "p.raw").string()) +
                                    " --size 6 --g 0.5 --convention physical");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const Volume phys = volren::read_raw(dir / "p.raw", {6, 6, 6}, volren::SampleType::float32);
  const Volume want = volren::henyey_greenstein_physical(6, 0.5f);
  EXPECT_TRUE(
      std::equal(phys.view<float>().begin(), phys.view<float>().end(), want.view<float>().begin()));

  for (const std::string& bad :
       {std::string("lut ") + shell_quote((dir / "x.png").string()),
        "lut " + shell_quote((dir / "y.raw").string()) + " --g 1.5",
        "lut " + shell_quote((dir / "z.raw").string()) + " --size 1",
        "lut " + shell_quote((dir / "w.raw").string()) + " --convention other"}) {
    SCOPED_TRACE(bad);
    const CliRun r = run_cli(dir, bad);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_FALSE(r.err.empty());
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

#endif

}  // namespace
