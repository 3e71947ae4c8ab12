// libFuzzer target: HDF5 files through list_hdf5_datasets, read_hdf5 and
// read_hdf5_attribute (include/volren/formats.hpp).
//
// Every dataset the file lists (at most four) is read; invariants on success as for the
// other readers (fuzz::check_loaded_volume: consistent dims and size, finite positive spacing,
// every voxel readable, stats()) and fuzz::ReadWatch around each read (bounded heap, nothing
// printed). And after every input no HDF5 file or object may be left
// open: a handle volren forgot to close on some error path is a leak that LeakSanitizer cannot
// see (the library frees it at exit).
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"

// libhdf5 sizes some allocations from metadata the file claims, unchecked -- even negative
// ones (realloc(-136) from H5MM_realloc). glibc returns NULL for those and libhdf5 reports an
// error; AddressSanitizer would abort instead. Let it return NULL too, as in production.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }

// libhdf5's metadata and chunk caches (1 MiB of chunks, a few MiB of metadata by default).
constexpr std::size_t kLibhdf5Heap = std::size_t{16} << 20;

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
    std::optional<volren::LoadedVolume> loaded;
    {
      volren::fuzz::ReadWatch watch(size, kLibhdf5Heap);
      try {
        loaded = volren::read_hdf5(path, name);
        watch.finish(&*loaded);
      } catch (const volren::Error&) {
        watch.finish(nullptr);
      }
    }
    if (loaded) volren::fuzz::check_loaded_volume(*loaded);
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
