// A stand-in for libhwy's hwy::platform::TimerResolution(), preloaded by scripts/leakcheck only
// when valgrind cannot run the real one.
//
// libhwy 1.0.3 (pulled in by libjxl, which libavcodec and Octave load) calls TimerResolution()
// from a static initializer, and that executes RDTSCP unconditionally. On a CPU (or VM) whose
// CPUID does not advertise RDTSCP the hardware still runs it, but valgrind refuses it with
// SIGILL, so every process that loads libhwy dies under valgrind before main(). The real
// function measures the timestamp counter's resolution in ticks for Highway's benchmarks; none
// of the code under test uses it, so a constant stands in. The call goes through libhwy's PLT,
// so a preloaded definition (of the same symbol version, HWY_0) takes its place.
#include <cstdint>

namespace hwy::platform {
std::uint64_t TimerResolution() { return 1; }
}  // namespace hwy::platform
