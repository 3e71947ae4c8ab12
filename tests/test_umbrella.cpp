// The umbrella header volren/volren.hpp: it includes every public header in include/volren/,
// and on its own it declares what each of them does (this file includes nothing else of volren).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "volren/volren.hpp"

namespace {

namespace fs = std::filesystem;

TEST(Umbrella, IncludesEveryPublicHeader) {
  const fs::path dir = fs::path(VOLREN_SOURCE_DIR) / "include" / "volren";
  std::ifstream in(dir / "volren.hpp");
  ASSERT_TRUE(in) << "cannot read " << (dir / "volren.hpp");
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::string> missing;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".hpp" || name == "volren.hpp") continue;
    if (text.str().find("#include \"volren/" + name + "\"") == std::string::npos) {
      missing.push_back(name);
    }
  }
  EXPECT_TRUE(missing.empty()) << "volren.hpp does not include "
                               << ::testing::PrintToString(missing);
}

TEST(Umbrella, DeclaresTheWholeApi) {
  // One name from each public header, taken by address or type, so that a header dropped from
  // the umbrella fails to compile here.
  [[maybe_unused]] auto* const animation = &volren::animate_camera;  // animation.hpp
  [[maybe_unused]] const volren::Camera camera{};                    // camera.hpp
  [[maybe_unused]] const volren::ErrorCategory category = volren::ErrorCategory::io;
  [[maybe_unused]] auto* const formats = &volren::have_hdf5;      // formats.hpp
  [[maybe_unused]] auto* const image_ops = &volren::complement;   // image_ops.hpp
  [[maybe_unused]] auto* const io = &volren::write_npy;           // io.hpp
  [[maybe_unused]] auto* const limits = &volren::max_host_bytes;  // limits.hpp
  [[maybe_unused]] auto* const movie = &volren::MovieWriter::mp4_supported;
  [[maybe_unused]] auto* const scene = &volren::load_scene;      // scene.hpp
  [[maybe_unused]] auto* const stereo = &volren::render_stereo;  // stereo.hpp
  [[maybe_unused]] const volren::Pass pass{};                    // pass.hpp
  [[maybe_unused]] const volren::Image image{};                  // image.hpp
  [[maybe_unused]] auto* const volume_ops = &volren::resize;     // volume_ops.hpp
  SUCCEED();
}

}  // namespace
