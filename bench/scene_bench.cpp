// Scene-file parsing time against the number of objects in the file, printed as a table: lights,
// volumes, passes and animation keyframes, from 1,000 to 300,000 of each. The time per object
// stays flat when parsing is linear in the file (docs/reliability.md records a run).
//
//   volren_scene_bench [--quick]     --quick: 1,000 and 10,000 objects only (the ctest check)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "volren/scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;

const char* const kHead = R"({"image": {"width": 4, "height": 3}, )";

/// ", "-joined item(i) for i in [0, n).
std::string list(std::size_t n, const std::function<std::string(std::size_t)>& item) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += (i > 0 ? ", " : "") + item(i);
  return out;
}

std::string lights(std::size_t n) {
  return kHead + std::string(R"("lights": [)") +
         list(n,
              [](std::size_t i) {
                return R"({"position": [)" + std::to_string(i) + R"(, 1, 2], "color": [1, 1, 1]})";
              }) +
         R"(], "volumes": {"v": {"constant": 0.5}}, "passes": [{"emission": "v", )"
         R"("absorption": "v"}]})";
}

std::string volumes(std::size_t n) {
  return kHead + std::string(R"("volumes": {)") +
         list(n,
              [](std::size_t i) { return "\"v" + std::to_string(i) + R"(": {"constant": 0.5})"; }) +
         R"(}, "passes": [{"emission": "v0", "absorption": "v0"}]})";
}

std::string passes(std::size_t n) {
  return kHead + std::string(R"("volumes": {"v": {"constant": 0.5}}, "passes": [)") +
         list(n,
              [](std::size_t) {
                return R"({"emission": "v", "absorption": "v", "factors": {"emission": 2}})";
              }) +
         "]}";
}

std::string keyframes(std::size_t n) {
  return kHead +
         std::string(
             R"("volumes": {"v": {"constant": 0.5}}, )"
             R"("passes": [{"emission": "v", "absorption": "v"}], "animation": {"frames": )") +
         std::to_string(n) + R"(, "keyframes": [)" +
         list(n,
              [](std::size_t i) {
                return R"({"frame": )" + std::to_string(i) +
                       R"(, "passes": [{"factors": {"emission": )" + std::to_string(i % 7) + "}}]}";
              }) +
         "]}}";
}

/// Seconds of the fastest of `runs` parses.
double parse_seconds(const std::string& text, int runs) {
  double best = 1e300;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    const volren::Scene s = volren::parse_scene(text, ".");
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
    if (s.passes.empty()) throw std::runtime_error("no passes");
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const std::vector<std::size_t> counts =
      quick ? std::vector<std::size_t>{1000, 10000}
            : std::vector<std::size_t>{1000, 10000, 30000, 100000, 300000};
  struct Kind {
    const char* name;
    std::string (*text)(std::size_t);
  };
  const Kind kinds[] = {
      {"lights", lights}, {"volumes", volumes}, {"passes", passes}, {"keyframes", keyframes}};
  try {
    std::printf("%-10s %9s %9s %10s %12s\n", "objects", "count", "MB", "parse s", "us/object");
    for (const Kind& k : kinds) {
      for (const std::size_t n : counts) {
        const std::string text = k.text(n);
        const double s = parse_seconds(text, n <= 30000 ? 3 : 1);
        std::printf("%-10s %9zu %9.2f %10.4f %12.3f\n", k.name, n, text.size() / 1e6, s,
                    s / static_cast<double>(n) * 1e6);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "volren_scene_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
