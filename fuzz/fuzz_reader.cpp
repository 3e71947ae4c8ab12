// libFuzzer target for one volume file reader of include/volren/formats.hpp, chosen at
// compile time: VOLREN_FUZZ_READER is a function LoadedVolume(const std::filesystem::path&)
// and VOLREN_FUZZ_EXTENSION the file name extension it expects (fuzz/CMakeLists.txt makes
// one target per reader with volren_fuzz_reader()).
//
// Invariants: fuzz::ReadWatch around the call (bounded heap, nothing printed) and on success
// fuzz::check_loaded_volume (fuzz_support.hpp).
#include <cstdint>
#include <optional>

#include "fuzz_support.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  volren::fuzz::initialize();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = volren::fuzz::write_file("input" VOLREN_FUZZ_EXTENSION, data, size);
  std::optional<volren::LoadedVolume> loaded;
  volren::fuzz::ReadWatch watch(size);
  try {
    loaded = volren::VOLREN_FUZZ_READER(path);
  } catch (const volren::Error&) {
    watch.finish(nullptr);
    return 0;
  }
  watch.finish(&*loaded);
  volren::fuzz::check_loaded_volume(*loaded);
  return 0;
}
