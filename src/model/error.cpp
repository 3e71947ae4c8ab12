// volren::Error and category names.
#include "volren/error.hpp"

namespace volren {

const char* to_string(ErrorCategory category) noexcept {
  switch (category) {
    case ErrorCategory::invalid_argument: return "invalid_argument";
    case ErrorCategory::out_of_host_memory: return "out_of_host_memory";
    case ErrorCategory::out_of_device_memory: return "out_of_device_memory";
    case ErrorCategory::io: return "io";
    case ErrorCategory::unsupported: return "unsupported";
    case ErrorCategory::device: return "device";
    case ErrorCategory::internal: return "internal";
  }
  return "internal";
}

Error::Error(ErrorCategory category, std::string argument, const std::string& rule)
    : std::runtime_error(argument.empty() ? rule : argument + ": " + rule),
      category_(category),
      argument_(std::move(argument)),
      rule_(rule) {}

}  // namespace volren
