// libFuzzer target: NPY images through volren::read_npy.
//
// Invariant on success: write_npy of the image read and read_npy of that file give the same
// size and bit-identical samples (the reader accepts only what the writer could have meant).
#include <cstdint>
#include <cstring>

#include "fuzz_support.hpp"
#include "volren/error.hpp"
#include "volren/io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  volren::fuzz::initialize();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = volren::fuzz::write_file("input.npy", data, size);
  volren::Image image;
  try {
    image = volren::read_npy(path);
  } catch (const volren::Error&) {
    return 0;
  }
  if (image.width < 1 || image.height < 1 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    volren::fuzz::invariant_failed("read_npy returned an inconsistent image");
  }
  const auto again_path = volren::fuzz::scratch_dir() / "again.npy";
  volren::Image again;
  try {
    volren::write_npy(again_path, image);
    again = volren::read_npy(again_path);
  } catch (const volren::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    volren::fuzz::invariant_failed("an image read_npy accepted does not round-trip");
  }
  if (again.width != image.width || again.height != image.height ||
      std::memcmp(again.rgba.data(), image.rgba.data(), image.rgba.size() * sizeof(float)) != 0) {
    volren::fuzz::invariant_failed("write_npy/read_npy changed the image");
  }
  return 0;
}
