// Checking CUDA runtime calls: every call goes through VOLREN_CUDA_CHECK, which
// turns a failure into volren::Error naming the call and the runtime's message.
//
// An allocation failure becomes ErrorCategory::out_of_device_memory (the caller
// can recover by releasing memory); everything else is ErrorCategory::device.
// Destructors use VOLREN_CUDA_CHECK_NOTHROW, which only clears the error.
#pragma once

#include <cuda_runtime.h>

#include <string>

#include "volren/error.hpp"

namespace volren::cuda {

[[noreturn]] inline void throw_cuda_error(cudaError_t err, const char* call, const char* file,
                                          int line) {
  // Reset the runtime's "last error" so a recoverable failure (e.g. an
  // allocation) does not resurface at the next unrelated check.
  (void)cudaGetLastError();
  const ErrorCategory category = err == cudaErrorMemoryAllocation
                                     ? ErrorCategory::out_of_device_memory
                                     : ErrorCategory::device;
  throw Error(category, call,
              std::string(cudaGetErrorName(err)) + " (" + cudaGetErrorString(err) + ") at " + file +
                  ":" + std::to_string(line));
}

inline void check(cudaError_t err, const char* call, const char* file, int line) {
  if (err != cudaSuccess) throw_cuda_error(err, call, file, line);
}

/// True when the allocation about to be made must fail (see
/// detail::cuda_fail_allocation_after); counts the allocations otherwise.
bool allocation_fault_injected() noexcept;

inline void check_nothrow(cudaError_t err) noexcept {
  if (err != cudaSuccess) (void)cudaGetLastError();
}

}  // namespace volren::cuda

#define VOLREN_CUDA_CHECK(call) ::volren::cuda::check((call), #call, __FILE__, __LINE__)
/// After every kernel launch: configuration errors surface here, not later.
#define VOLREN_CUDA_CHECK_LAUNCH(what) \
  ::volren::cuda::check(cudaGetLastError(), "launch of " what, __FILE__, __LINE__)
#define VOLREN_CUDA_CHECK_NOTHROW(call) ::volren::cuda::check_nothrow(call)
/// VOLREN_CUDA_CHECK for an allocation: honours the test hook
/// detail::cuda_fail_allocation_after (the runtime is not called then).
#define VOLREN_CUDA_CHECK_ALLOC(call)                                                         \
  ::volren::cuda::check(                                                                      \
      ::volren::cuda::allocation_fault_injected() ? cudaErrorMemoryAllocation : (call), #call, \
      __FILE__, __LINE__)
