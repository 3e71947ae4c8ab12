// libFuzzer target: headerless raw volumes through volren::read_raw.
//
// Input layout: byte 0 picks the sample type (bits 0-1: float32, uint16, uint8), the endian
// (bit 2) and whether dims come from bytes 1-3 (bit 3 clear: each extent 1 + byte) or are
// fitted to the payload (bit 3 set: nx = payload / sample size, so the sizes match and the
// read succeeds). The payload after byte 3 is the file. Invariants on success: the volume
// has the requested dims and type, at() equals the bytes decoded independently here, and
// stats() counts the non-finite float samples the decode sees.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

#include "fuzz_support.hpp"
#include "volren/error.hpp"
#include "volren/io.hpp"

namespace {

float decode(const std::uint8_t* p, volren::SampleType type, bool big) {
  const std::size_t n = volren::bytes_per_sample(type);
  std::uint8_t b[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) b[i] = big ? p[n - 1 - i] : p[i];
  switch (type) {
    case volren::SampleType::float32: {
      float f;
      std::memcpy(&f, b, 4);
      return f;
    }
    // Every type samples in its stored units (SPEC §1).
    case volren::SampleType::uint16: return static_cast<float>(b[0] | (b[1] << 8));
    case volren::SampleType::uint8: return static_cast<float>(b[0]);
  }
  return 0.0f;
}

bool same(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  volren::fuzz::initialize();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  static constexpr volren::SampleType kTypes[] = {
      volren::SampleType::float32, volren::SampleType::uint16, volren::SampleType::uint8,
      volren::SampleType::float32};
  const volren::SampleType type = kTypes[data[0] & 3];
  const bool big = (data[0] & 4) != 0;
  const std::uint8_t* payload = data + 4;
  const std::size_t payload_size = size - 4;
  const std::size_t sample = volren::bytes_per_sample(type);
  volren::Dims dims{1u + data[1], 1u + data[2], 1u + data[3]};
  if ((data[0] & 8) != 0) dims = {payload_size / sample > 0 ? payload_size / sample : 1, 1, 1};

  const auto path = volren::fuzz::write_file("input.raw", payload, payload_size);
  std::optional<volren::Volume> read;
  try {
    read = volren::read_raw(path, dims, type, big ? volren::Endian::big : volren::Endian::little);
  } catch (const volren::Error&) {
    return 0;
  }
  const volren::Volume& v = *read;
  if (!(v.dims() == dims) || v.type() != type || v.bytes() != payload_size) {
    volren::fuzz::invariant_failed("read_raw returned other dims, type or size");
  }
  std::size_t nonfinite = 0;
  std::size_t idx = 0;
  for (std::size_t k = 0; k < dims.z; ++k) {
    for (std::size_t j = 0; j < dims.y; ++j) {
      for (std::size_t i = 0; i < dims.x; ++i, ++idx) {
        const float expected = decode(payload + idx * sample, type, big);
        nonfinite += !std::isfinite(expected);
        if (!same(v.at(i, j, k), expected)) volren::fuzz::invariant_failed("sample differs");
      }
    }
  }
  if (v.stats().nonfinite != nonfinite) volren::fuzz::invariant_failed("nonfinite count");
  return 0;
}
