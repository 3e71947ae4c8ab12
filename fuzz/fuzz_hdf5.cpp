// libFuzzer target: HDF5 files through list_hdf5_datasets, read_hdf5 and
// read_hdf5_attribute (include/volren/formats.hpp).
//
// Every dataset the file lists (at most four) is read; invariants on success as for the
// other readers: consistent dims and size, finite positive spacing, every voxel readable. And
// after every input no HDF5 file or object may be left open: a handle volren forgot to close
// on some error path is a leak that LeakSanitizer cannot see (the library frees it at exit).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"

#include <hdf5.h>

// libhdf5 sizes some allocations from metadata the file claims, unchecked -- even negative
// ones (realloc(-136) from H5MM_realloc). glibc returns NULL for those and libhdf5 reports an
// error; AddressSanitizer would abort instead. Let it return NULL too, as in production.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }

namespace {

void check(const volren::LoadedVolume& loaded) {
  const volren::Volume& v = loaded.volume;
  const volren::Dims d = v.dims();
  if (d.x < 1 || d.y < 1 || d.z < 1 ||
      v.bytes() != d.count() * volren::bytes_per_sample(v.type())) {
    volren::fuzz::invariant_failed("inconsistent dims or size");
  }
  const volren::Vec3 s = loaded.spacing;
  if (!(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z) && s.x > 0 && s.y > 0 &&
        s.z > 0)) {
    volren::fuzz::invariant_failed("spacing not finite and > 0");
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < d.z; ++k) {
    for (std::size_t j = 0; j < d.y; ++j) {
      for (std::size_t i = 0; i < d.x; ++i) sum += v.at(i, j, k);
    }
  }
  volatile double sink = sum;
  (void)sink;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  volren::fuzz::initialize();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = volren::fuzz::write_file("input.h5", data, size);
  std::vector<std::string> names;
  try {
    names = volren::list_hdf5_datasets(path);
  } catch (const volren::Error&) {
    if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) != 0) {
      volren::fuzz::invariant_failed("an HDF5 file or object was left open");
    }
    return 0;
  }
  if (names.size() > 4) names.resize(4);
  for (const std::string& name : names) {
    try {
      check(volren::read_hdf5(path, name));
    } catch (const volren::Error&) {
    }
    try {
      (void)volren::read_hdf5_attribute(path, name, "element_size_um");
    } catch (const volren::Error&) {
    }
  }
  // A name that is not in the file: the error path that lists the datasets.
  try {
    (void)volren::read_hdf5(path, "/no/such/dataset");
  } catch (const volren::Error&) {
  }
  if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) != 0) {
    volren::fuzz::invariant_failed("an HDF5 file or object was left open");
  }
  return 0;
}
