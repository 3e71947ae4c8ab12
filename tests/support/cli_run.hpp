// Running the built `volren` tool from tests: shell quoting and one run with its exit code,
// stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/scratch_dir.hpp"

namespace volren::test {

/// `s` as one single-quoted sh word.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct CliRun {
  int exit_code = -1;  ///< -1 when the tool did not exit normally
  std::string out;
  std::string err;
};

#if defined(VOLREN_CLI_PATH)
/// Runs `volren ARGS` (ARGS already quoted) with stdout and stderr captured in files of `dir`.
inline CliRun run_cli(const ScratchDir& dir, const std::string& args) {
  const std::filesystem::path out = dir / "cli_stdout.txt";
  const std::filesystem::path err = dir / "cli_stderr.txt";
  const std::string cmd = shell_quote(VOLREN_CLI_PATH) + " " + args + " >" +
                          shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ScratchDir::read(out);
  r.err = ScratchDir::read(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}
#endif

}  // namespace volren::test
