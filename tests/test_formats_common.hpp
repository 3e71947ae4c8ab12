// Helpers shared by the volume-format tests (tests/test_formats_*.cpp): error expectations,
// running the formats' own command-line tools, and volumes whose values encode their position.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "volren/error.hpp"
#include "volren/volume.hpp"

namespace volren::test {

/// True when `tool` is on PATH.
inline bool have_tool(const std::string& tool) {
  return std::system(("command -v " + shell_quote(tool) + " >/dev/null 2>&1").c_str()) == 0;
}

/// The first of `names` on PATH, or "" (teem's unu is teem-unu on Debian).
inline std::string find_tool(std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (have_tool(n)) return n;
  }
  return {};
}

struct ToolResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command, capturing its output in `log`.
inline ToolResult run_tool(const std::string& command, const std::filesystem::path& log) {
  const std::string full = command + " >" + shell_quote(log.string()) + " 2>&1";
  const int status = std::system(full.c_str());
  ToolResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log, std::ios::binary);
  r.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

/// Expects `f` to throw volren::Error of `category` whose message holds every one of `parts`,
/// and the library to print nothing on stderr meanwhile (libraries here must not print).
template <class F>
void expect_error(F&& f, ErrorCategory category, const std::vector<std::string>& parts) {
  testing::internal::CaptureStderr();
  bool threw = false;
  std::string what;
  ErrorCategory got = ErrorCategory::internal;
  try {
    f();
  } catch (const Error& e) {
    threw = true;
    what = e.what();
    got = e.category();
  } catch (const std::exception& e) {
    what = std::string("non-volren exception: ") + e.what();
  }
  const std::string printed = testing::internal::GetCapturedStderr();
  ASSERT_TRUE(threw) << "expected volren::Error; " << what;
  EXPECT_EQ(got, category) << what;
  for (const std::string& p : parts) {
    EXPECT_NE(what.find(p), std::string::npos) << "\"" << what << "\" lacks \"" << p << "\"";
  }
  EXPECT_EQ(printed, "") << "the library printed to stderr";
}

/// A value that encodes voxel (i, j, k), distinct for x < 8 and y < 4. Small on purpose: for
/// dims up to 7 x 3 x 4 it stays below 128, so uint8 and int8 tests can add offsets.
inline double code(std::size_t i, std::size_t j, std::size_t k) {
  return static_cast<double>(i + 8 * j + 32 * k);
}

/// A volume of type T with value code(i, j, k) + offset at each voxel (x fastest).
template <class T>
Volume coded_volume(Dims d, double offset = 0.0) {
  std::vector<T> data(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i)
        data[i + d.x * (j + d.y * k)] = static_cast<T>(code(i, j, k) + offset);
  return Volume::from_vector<T>(d, std::move(data));
}

/// Expects every voxel of `v` (of type T) to equal code(i, j, k) + offset exactly.
template <class T>
void expect_coded(const Volume& v, Dims d, double offset = 0.0) {
  ASSERT_EQ(v.dims(), d);
  ASSERT_EQ(v.type(), sample_type_of<T>());
  const auto data = v.view<T>();
  std::size_t wrong = 0;
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) {
        const T want = static_cast<T>(code(i, j, k) + offset);
        if (data[i + d.x * (j + d.y * k)] != want && wrong++ < 5) {
          ADD_FAILURE() << "voxel (" << i << ", " << j << ", " << k << ") is "
                        << +data[i + d.x * (j + d.y * k)] << ", expected " << +want;
        }
      }
  EXPECT_EQ(wrong, 0u);
}

/// Cuts a file to `bytes` bytes.
inline void truncate_file(const std::filesystem::path& p, std::uintmax_t bytes) {
  std::filesystem::resize_file(p, bytes);
}

/// Names in `dir` (to check that failed writes leave no temporary files).
inline std::vector<std::string> file_names(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    out.push_back(e.path().filename().string());
  }
  return out;
}

}  // namespace volren::test
