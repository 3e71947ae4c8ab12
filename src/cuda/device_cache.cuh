// Device memory manager of the CUDA backend (SPEC §10).
//
// Volumes live on the device as a cudaArray plus a texture object, cached by
// (Volume::id(), Volume::version()): a volume is uploaded only when that pair
// is not resident, once however many roles and passes use it. A newer version
// of a resident volume is uploaded into the existing array, and only the
// sub-box that changed when Volume::changed_since() knows it.
//
// Before allocating, the bytes needed are compared with cudaMemGetInfo's free
// bytes. On a shortage, volumes the current scene does not use are evicted
// (least recently used first) -- but only when that makes the scene fit; when
// it cannot fit, nothing is evicted and Error(out_of_device_memory) names both
// numbers, so the resident set is exactly what it was.
//
// All uploads go through pinned staging memory (two buffers of at most
// kMaxStagingChunk bytes, reused and grown as needed) and cudaMemcpy3DAsync on
// the backend's one stream, so any (pageable) host memory is accepted.
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "volren/renderer.hpp"
#include "volren/volume.hpp"

namespace volren::cuda {

/// A non-constant volume the current scene samples, with its roles.
struct VolumeUse {
  const Volume* volume = nullptr;
  std::vector<std::string> roles;  ///< e.g. {"emission", "absorption"}
  std::string first_use;           ///< e.g. "passes[0].emission", for error messages
};

/// Pinned, double-buffered host staging memory for uploads.
class StagingBuffers {
 public:
  static constexpr std::size_t kMaxStagingChunk = std::size_t{32} << 20;

  StagingBuffers() = default;
  ~StagingBuffers();
  StagingBuffers(const StagingBuffers&) = delete;
  StagingBuffers& operator=(const StagingBuffers&) = delete;

  /// Copies voxel box `box` of `volume` to the same position in `array`;
  /// returns the bytes uploaded. The copies are queued on `stream`; the
  /// source may change once this returns.
  std::size_t upload(const Volume& volume, const Box& box, cudaArray_t array, cudaStream_t stream);

  /// Pinned bytes held (both buffers).
  std::size_t bytes() const { return 2 * capacity_; }
  /// Frees the pinned memory (waits for copies still reading it).
  void release() noexcept;

 private:
  void reserve(std::size_t bytes);

  struct Slot {
    void* host = nullptr;
    cudaEvent_t done = nullptr;  ///< recorded after the copy that reads `host`
  };
  Slot slots_[2];
  std::size_t capacity_ = 0;  ///< bytes per slot
};

/// One volume on the device: a cudaArray and its texture object (owning).
class DeviceVolume {
 public:
  DeviceVolume() = default;
  DeviceVolume(Dims dims, SampleType type);  ///< allocates; throws Error
  ~DeviceVolume() { reset(); }
  DeviceVolume(DeviceVolume&& other) noexcept { *this = std::move(other); }
  DeviceVolume& operator=(DeviceVolume&& other) noexcept;
  DeviceVolume(const DeviceVolume&) = delete;
  DeviceVolume& operator=(const DeviceVolume&) = delete;

  cudaArray_t array() const { return array_; }
  cudaTextureObject_t texture() const { return texture_; }
  void reset() noexcept;

 private:
  cudaArray_t array_ = nullptr;
  cudaTextureObject_t texture_ = 0;
};

class DeviceCache {
 public:
  /// `max_extent`: the device's largest 3-D texture (cudaDeviceProp::maxTexture3D).
  DeviceCache(cudaStream_t stream, Dims max_extent) : stream_(stream), max_extent_(max_extent) {}
  ~DeviceCache() { release(); }
  DeviceCache(const DeviceCache&) = delete;
  DeviceCache& operator=(const DeviceCache&) = delete;

  /// Makes every volume of `uses` resident at its current version (one entry
  /// per id; the caller merges roles). `extra_bytes` of device memory, which
  /// the caller allocates right after, count in the free-memory check.
  /// Throws Error(out_of_device_memory) naming the bytes needed and free, or
  /// Error(unsupported) for a volume above the device's texture limits; either
  /// way before anything resident changed.
  void ensure_resident(const std::vector<VolumeUse>& uses, std::size_t extra_bytes);

  /// Texture of a resident volume (after ensure_resident for this frame).
  cudaTextureObject_t texture(std::uint64_t id) const;
  /// The cudaArray of a resident volume (for kernels that read voxels exactly).
  cudaArray_t array(std::uint64_t id) const;

  /// Fills volumes, upload counters and adds volume and staging bytes.
  void fill_report(MemoryReport& report) const;
  std::size_t staging_bytes() const { return staging_.bytes(); }

  /// Frees every device volume and the staging memory; counters stay.
  void release() noexcept;

 private:
  struct Entry {
    std::uint64_t version = 0;
    bool valid = false;  ///< the array holds `version` (false until the first upload completes)
    Dims dims;
    SampleType type = SampleType::float32;
    std::size_t bytes = 0;
    std::vector<std::string> roles;
    std::uint64_t last_used = 0;  ///< frame number
    DeviceVolume device;
  };

  cudaStream_t stream_;
  Dims max_extent_;
  std::map<std::uint64_t, Entry> entries_;
  StagingBuffers staging_;
  std::uint64_t frame_ = 0;
  std::uint64_t upload_count_ = 0;
  std::uint64_t upload_bytes_ = 0;
};

}  // namespace volren::cuda
