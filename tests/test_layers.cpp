// The library's layers include only downward (docs/style.md): core -> model -> render (with the
// cpu and cuda backends) -> io -> frames, and the front ends (cli, matlab) only the public API.
// Read from the source tree: every quoted #include of every source file, checked against the
// layer of its folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = VOLREN_SOURCE_DIR;

// Layer ranks: a file may include headers of its own rank or lower.
enum Rank { kCore = 0, kModel = 1, kRender = 2, kIo = 3, kFrames = 4, kFrontEnd = 5 };

/// The layer of a public header (include/volren/NAME).
int public_rank(const std::string& name) {
  static const std::map<std::string, int> ranks = {
      {"config.hpp", kCore},      {"math.hpp", kCore},          {"light.hpp", kCore},
      {"volume.hpp", kCore},  // SampleType; the Volume handle itself is model code
      {"error.hpp", kModel},      {"camera.hpp", kModel},       {"pass.hpp", kModel},
      {"animation.hpp", kModel},  {"illumination.hpp", kModel}, {"image.hpp", kModel},
      {"image_ops.hpp", kModel},  {"limits.hpp", kModel},       {"phantom.hpp", kModel},
      {"volume_ops.hpp", kModel}, {"renderer.hpp", kRender},    {"io.hpp", kIo},
      {"formats.hpp", kIo},       {"movie.hpp", kIo},           {"build_info.hpp", kIo},
      {"scene.hpp", kIo},         {"stereo.hpp", kFrames},      {"frames.hpp", kFrames},
      {"volren.hpp", kFrontEnd},  {"clipping.hpp", kModel},     {"render_mode.hpp", kModel},
      {"combine.hpp", kRender},   {"transfer.hpp", kModel},     {"shading.hpp", kModel},
      {"interpolation.hpp", kModel},
  };
  const auto it = ranks.find(name);
  return it == ranks.end() ? -1 : it->second;
}

/// The layer of a folder under src/ (private headers included as "folder/name.hpp").
int folder_rank(const std::string& folder) {
  static const std::map<std::string, int> ranks = {
      {"core", kCore},   {"model", kModel}, {"render", kRender}, {"cpu", kRender},
      {"cuda", kRender}, {"io", kIo},       {"frames", kFrames},
  };
  const auto it = ranks.find(folder);
  return it == ranks.end() ? -1 : it->second;
}

std::vector<std::string> quoted_includes(const fs::path& file) {
  static const std::regex include(R"re(^\s*#\s*include\s*"([^"]+)")re");
  std::vector<std::string> out;
  std::ifstream in(file);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, include)) out.push_back(m[1]);
  }
  return out;
}

bool is_source(const fs::path& p) {
  static const std::set<std::string> exts = {".cpp", ".hpp", ".cu", ".cuh"};
  return exts.count(p.extension().string()) > 0;
}

/// Every violation of the rule in `dir` for files of layer `rank`; `public_only` forbids
/// private src/ headers (front ends). Includes of the file's own folder are always allowed.
void check(const fs::path& dir, int rank, bool public_only, std::vector<std::string>& errors) {
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file() || !is_source(entry.path())) continue;
    const std::string where = fs::relative(entry.path(), kRoot).string();
    for (const std::string& inc : quoted_includes(entry.path())) {
      const fs::path p(inc);
      const std::string head = p.begin()->string();
      if (head == "volren") {
        const int r = public_rank(p.filename().string());
        if (r < 0) {
          errors.push_back(where + ": includes " + inc + ", a header of no known layer");
        } else if (r > rank) {
          errors.push_back(where + ": includes " + inc + " from a higher layer");
        }
        continue;
      }
      const int r = folder_rank(head);
      if (r < 0) continue;  // the file's own folder (front ends, tests' support headers)
      if (public_only) {
        errors.push_back(where + ": includes the library's private header " + inc);
      } else if (r > rank) {
        errors.push_back(where + ": includes " + inc + " from a higher layer");
      }
    }
  }
}

TEST(Layers, LibraryIncludesOnlyDownward) {
  std::vector<std::string> errors;
  for (const char* folder : {"core", "model", "render", "cpu", "cuda", "io", "frames"}) {
    check(kRoot / "src" / folder, folder_rank(folder), false, errors);
  }
  for (const std::string& e : errors) ADD_FAILURE() << e;
}

TEST(Layers, PublicHeadersIncludeOnlyDownward) {
  std::vector<std::string> errors;
  for (const auto& entry : fs::directory_iterator(kRoot / "include" / "volren")) {
    const std::string name = entry.path().filename().string();
    const int rank = public_rank(name);
    if (rank < 0) {
      errors.push_back("include/volren/" + name + " has no layer in this test's table");
      continue;
    }
    for (const std::string& inc : quoted_includes(entry.path())) {
      const int r = public_rank(fs::path(inc).filename().string());
      if (r > rank) errors.push_back("include/volren/" + name + ": includes " + inc);
    }
  }
  for (const std::string& e : errors) ADD_FAILURE() << e;
}

TEST(Layers, FrontEndsUseOnlyThePublicApi) {
  std::vector<std::string> errors;
  check(kRoot / "cli", kFrontEnd, true, errors);
  check(kRoot / "matlab" / "src", kFrontEnd, true, errors);
  for (const std::string& e : errors) ADD_FAILURE() << e;
}

TEST(Layers, TheCheckSeesViolations) {
  // A scratch tree with one file per kind of violation, so the checks above cannot pass
  // vacuously (for example by reading no files).
  const fs::path dir = fs::temp_directory_path() / ("volren_layers_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "a.cpp")
      << "#include \"volren/frames.hpp\"\n#include \"render/prepare.hpp\"\n";
  std::vector<std::string> errors;
  check(dir, kModel, false, errors);
  EXPECT_EQ(errors.size(), 2u);
  errors.clear();
  check(dir, kFrontEnd, true, errors);
  EXPECT_EQ(errors.size(), 1u);  // the private header
  fs::remove_all(dir);
}

}  // namespace
