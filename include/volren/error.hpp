// The one exception type the library throws at its API boundary.
#pragma once

#include <stdexcept>
#include <string>

namespace volren {

enum class ErrorCategory {
  invalid_argument,      ///< a value breaks a documented rule (SPEC §12)
  out_of_host_memory,    ///< a host allocation would exceed what is allowed or available
  out_of_device_memory,  ///< the device lacks the free memory a render needs (SPEC §10)
  io,                    ///< a file could not be read or written
  unsupported,           ///< valid request this build or device cannot serve (e.g. no CUDA)
  device,                ///< the GPU runtime reported an error
  internal,              ///< a bug in volren
};

/// Stable lower-case name, used by front ends for error identifiers
/// ("invalid_argument" becomes MATLAB's "volren:invalidArgument").
const char* to_string(ErrorCategory category) noexcept;

class Error : public std::runtime_error {
 public:
  /// `argument` names what was wrong ("passes[0].opacity_threshold", "dims");
  /// `rule` says what was expected. what() is "argument: rule".
  Error(ErrorCategory category, std::string argument, const std::string& rule);

  ErrorCategory category() const noexcept { return category_; }
  const std::string& argument() const noexcept { return argument_; }
  /// what() without the "argument: " in front.
  const std::string& rule() const noexcept { return rule_; }

 private:
  ErrorCategory category_;
  std::string argument_;
  std::string rule_;
};

}  // namespace volren
