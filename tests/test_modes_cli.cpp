// `volren render --mode NAME` and `--iso-level L` (docs/modes.md): every pass in the mode, the
// values against closed forms, and the flags' errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli_run.hpp"
#include "support/scratch_dir.hpp"
#include "volren/image.hpp"
#include "volren/io.hpp"

namespace {

#if defined(VOLREN_CLI_PATH)

namespace fs = std::filesystem;
using volren::test::CliRun;
using volren::test::run_cli;
using volren::test::ScratchDir;
using volren::test::shell_quote;

// Two passes over constant volumes of 2 and 0.5: in a projection mode each pixel whose ray
// crosses the box is (2 + 0.5) * C summed over the passes, with alpha 2 (one per pass).
constexpr const char* kScene = R"({
  "image": {"width": 9, "height": 7},
  "volumes": {"glow": {"constant": 2.0}, "dim": {"constant": 0.5}},
  "passes": [{"emission": "glow", "absorption": "glow", "color": [1, 0, 0]},
             {"emission": "dim", "absorption": "dim", "color": [0, 1, 0]}]
})";

TEST(CliModes, ModeAppliesToEveryPass) {
  ScratchDir dir;
  const fs::path scene = dir.write("two.json", kScene);
  const fs::path out = dir / "m.npy";
  for (const char* mode : {"mip", "minip", "average", "attenuated_mip"}) {
    SCOPED_TRACE(mode);
    const CliRun r = run_cli(dir, "render " + shell_quote(scene.string()) + " -o " +
                                      shell_quote(out.string()) + " --backend cpu --mode " + mode);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const volren::Image img = volren::read_npy(out);
    const float* centre = img.pixel(4, 3);
    EXPECT_FLOAT_EQ(centre[0], 2.0f);
    EXPECT_FLOAT_EQ(centre[1], 0.5f);
    EXPECT_FLOAT_EQ(centre[3], 2.0f);
  }
  // --iso-level: the constant 2 is >= 1.5 at the first sample (a hit at the box face, flat
  // colour 1.5 * C without lights); the constant 0.5 never reaches it.
  const CliRun iso =
      run_cli(dir, "render " + shell_quote(scene.string()) + " -o " + shell_quote(out.string()) +
                       " --backend cpu --quiet --mode isosurface --iso-level 1.5");
  ASSERT_EQ(iso.exit_code, 0) << iso.err;
  const volren::Image img = volren::read_npy(out);
  EXPECT_FLOAT_EQ(img.pixel(4, 3)[0], 1.5f);
  EXPECT_FLOAT_EQ(img.pixel(4, 3)[1], 0.0f);
  EXPECT_FLOAT_EQ(img.pixel(4, 3)[3], 1.0f);
}

TEST(CliModes, BadFlagsNameTheFlag) {
  ScratchDir dir;
  const fs::path scene = dir.write("two.json", kScene);
  const std::string base = "render " + shell_quote(scene.string()) + " -o " +
                           shell_quote((dir / "m.npy").string()) + " --backend cpu ";
  const CliRun bad_mode = run_cli(dir, base + "--mode maximum");
  EXPECT_EQ(bad_mode.exit_code, 2);
  EXPECT_NE(bad_mode.err.find("--mode: must be one of \"composite\""), std::string::npos)
      << bad_mode.err;
  const CliRun bad_level = run_cli(dir, base + "--mode isosurface --iso-level nan");
  EXPECT_NE(bad_level.exit_code, 0);
  EXPECT_NE(bad_level.err.find("--iso-level"), std::string::npos) << bad_level.err;
}

#endif

}  // namespace
