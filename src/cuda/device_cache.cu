// Device memory manager of the CUDA backend; see device_cache.cuh.
#include <algorithm>
#include <cstring>
#include <set>
#include <thread>
#include <utility>

#include "cuda/cuda_check.hpp"
#include "cuda/device_cache.cuh"
#include "volren/error.hpp"

namespace volren::cuda {
namespace {

cudaChannelFormatDesc channel_desc(SampleType type) {
  switch (type) {
    case SampleType::uint8:
      return cudaCreateChannelDesc<unsigned char>();
    case SampleType::uint16:
      return cudaCreateChannelDesc<unsigned short>();
    case SampleType::float32:
    default:
      return cudaCreateChannelDesc<float>();
  }
}

std::string dims_text(const Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

/// Copies voxel box (origin, extent) of a volume of dims n into `dst`, packed
/// x fastest. Large copies are split over a few threads: a single core's
/// memcpy (~10 GB/s) would otherwise be slower than the DMA it feeds.
void pack_box(const unsigned char* src, Dims n, std::size_t elem, Dims origin, Dims extent,
              unsigned char* dst) {
  const std::size_t row = extent.x * elem;
  const std::size_t slice = row * extent.y;
  auto copy_slices = [&](std::size_t z_begin, std::size_t z_end) {
    for (std::size_t z = z_begin; z < z_end; ++z) {
      const unsigned char* s =
          src + ((origin.z + z) * n.y + origin.y) * n.x * elem + origin.x * elem;
      unsigned char* d = dst + z * slice;
      if (extent.x == n.x) {
        std::memcpy(d, s, slice);  // whole rows: the slice's rows are contiguous
      } else {
        for (std::size_t y = 0; y < extent.y; ++y)
          std::memcpy(d + y * row, s + y * n.x * elem, row);
      }
    }
  };
  const std::size_t total = slice * extent.z;
  constexpr std::size_t kPerThread = std::size_t{4} << 20;
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = std::min({std::size_t{8}, hw, extent.z, total / kPerThread + 1});
  if (threads <= 1) {
    copy_slices(0, extent.z);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  const std::size_t per = (extent.z + threads - 1) / threads;
  for (std::size_t t = 1; t < threads; ++t) {
    const std::size_t b = std::min(extent.z, t * per), e = std::min(extent.z, (t + 1) * per);
    if (b < e) pool.emplace_back(copy_slices, b, e);
  }
  copy_slices(0, std::min(extent.z, per));
  for (auto& th : pool) th.join();
}

}  // namespace

// ---------------------------------------------------------------- staging

StagingBuffers::~StagingBuffers() { release(); }

void StagingBuffers::release() noexcept {
  for (Slot& s : slots_) {
    if (s.done) {
      VOLREN_CUDA_CHECK_NOTHROW(cudaEventSynchronize(s.done));
      VOLREN_CUDA_CHECK_NOTHROW(cudaEventDestroy(s.done));
      s.done = nullptr;
    }
    if (s.host) {
      VOLREN_CUDA_CHECK_NOTHROW(cudaFreeHost(s.host));
      s.host = nullptr;
    }
  }
  capacity_ = 0;
}

void StagingBuffers::reserve(std::size_t bytes) {
  if (bytes <= capacity_) return;
  release();
  for (Slot& s : slots_) {
    VOLREN_CUDA_CHECK(cudaEventCreateWithFlags(&s.done, cudaEventDisableTiming));
    VOLREN_CUDA_CHECK_ALLOC(cudaHostAlloc(&s.host, bytes, cudaHostAllocDefault));
  }
  capacity_ = bytes;
}

std::size_t StagingBuffers::upload(const Volume& volume, const Box& box, cudaArray_t array,
                                   cudaStream_t stream) {
  if (box.empty()) return 0;
  const Dims n = volume.dims();
  const std::size_t elem = bytes_per_sample(volume.type());
  const Dims ext = box.extent;
  const std::size_t row = ext.x * elem;
  const std::size_t slice = row * ext.y;
  // A chunk is whole slices when one slice fits, else rows of one slice.
  std::size_t chunk_slices = 1, chunk_rows = ext.y;
  if (slice <= kMaxStagingChunk) {
    chunk_slices = std::min(ext.z, kMaxStagingChunk / slice);
  } else {
    chunk_rows = std::max<std::size_t>(1, kMaxStagingChunk / row);
  }
  reserve(chunk_slices * chunk_rows * row);

  const auto* src = static_cast<const unsigned char*>(volume.data());
  int slot = 0;
  for (std::size_t z0 = 0; z0 < ext.z; z0 += chunk_slices) {
    const std::size_t nz = std::min(chunk_slices, ext.z - z0);
    for (std::size_t y0 = 0; y0 < ext.y; y0 += chunk_rows) {
      const std::size_t ny = std::min(chunk_rows, ext.y - y0);
      Slot& s = slots_[slot];
      slot ^= 1;
      // The copy queued from this buffer two chunks ago must be done before we
      // overwrite it; meanwhile the other buffer's copy keeps the DMA busy.
      VOLREN_CUDA_CHECK(cudaEventSynchronize(s.done));
      const Dims origin{box.origin.x, box.origin.y + y0, box.origin.z + z0};
      pack_box(src, n, elem, origin, Dims{ext.x, ny, nz}, static_cast<unsigned char*>(s.host));
      cudaMemcpy3DParms p{};
      p.srcPtr = make_cudaPitchedPtr(s.host, row, ext.x, ny);
      p.dstArray = array;
      p.dstPos = make_cudaPos(origin.x, origin.y, origin.z);  // elements, for an array
      p.extent = make_cudaExtent(ext.x, ny, nz);
      p.kind = cudaMemcpyHostToDevice;
      VOLREN_CUDA_CHECK(cudaMemcpy3DAsync(&p, stream));
      VOLREN_CUDA_CHECK(cudaEventRecord(s.done, stream));
    }
  }
  return slice * ext.z;
}

// ---------------------------------------------------------------- device volume

DeviceVolume::DeviceVolume(Dims dims, SampleType type) {
  const cudaChannelFormatDesc desc = channel_desc(type);
  VOLREN_CUDA_CHECK_ALLOC(
      cudaMalloc3DArray(&array_, &desc, make_cudaExtent(dims.x, dims.y, dims.z), 0));
  cudaResourceDesc res{};
  res.resType = cudaResourceTypeArray;
  res.res.array.array = array_;
  cudaTextureDesc tex{};
  for (auto& mode : tex.addressMode) mode = cudaAddressModeClamp;
  tex.filterMode = cudaFilterModeLinear;
  // Integer samples stay 1 or 2 bytes on the device and read as v/255, v/65535; the sampler
  // multiplies the read back by the type's maximum (TextureRole::scale).
  tex.readMode =
      type == SampleType::float32 ? cudaReadModeElementType : cudaReadModeNormalizedFloat;
  tex.normalizedCoords = 1;
  const cudaError_t err = cudaCreateTextureObject(&texture_, &res, &tex, nullptr);
  if (err != cudaSuccess) {
    reset();  // the constructor did not complete: the destructor will not run
    check(err, "cudaCreateTextureObject(&texture_, &res, &tex, nullptr)", __FILE__, __LINE__);
  }
}

DeviceVolume& DeviceVolume::operator=(DeviceVolume&& other) noexcept {
  if (this != &other) {
    reset();
    array_ = std::exchange(other.array_, nullptr);
    texture_ = std::exchange(other.texture_, 0);
  }
  return *this;
}

void DeviceVolume::reset() noexcept {
  if (texture_) VOLREN_CUDA_CHECK_NOTHROW(cudaDestroyTextureObject(texture_));
  if (array_) VOLREN_CUDA_CHECK_NOTHROW(cudaFreeArray(array_));
  texture_ = 0;
  array_ = nullptr;
}

// ---------------------------------------------------------------- cache

void DeviceCache::ensure_resident(const std::vector<VolumeUse>& uses, std::size_t extra_bytes) {
  ++frame_;
  // 1. Plan: what is new, what fits. Nothing changes until the plan holds.
  std::set<std::uint64_t> used;
  std::size_t new_bytes = 0;
  std::size_t new_count = 0;
  const VolumeUse* largest_new = nullptr;
  for (const VolumeUse& u : uses) {
    const Volume& v = *u.volume;
    const Dims d = v.dims();
    if (d.x > max_extent_.x || d.y > max_extent_.y || d.z > max_extent_.z) {
      throw Error(ErrorCategory::unsupported, u.first_use,
                  "volume of dims " + dims_text(d) + " exceeds the device's 3-D texture limit " +
                      dims_text(max_extent_));
    }
    used.insert(v.id());
    if (entries_.count(v.id()) == 0) {
      new_bytes += v.bytes();
      ++new_count;
      if (!largest_new || v.bytes() > largest_new->volume->bytes()) largest_new = &u;
    }
  }
  const std::size_t needed = new_bytes + extra_bytes;
  if (needed > 0) {
    std::size_t free_bytes = 0, total_bytes = 0;
    VOLREN_CUDA_CHECK(cudaMemGetInfo(&free_bytes, &total_bytes));
    if (needed > free_bytes) {
      std::vector<std::pair<std::uint64_t, std::uint64_t>> evictable;  // (last_used, id)
      std::size_t evictable_bytes = 0;
      for (const auto& [id, e] : entries_) {
        if (used.count(id) == 0) {
          evictable.emplace_back(e.last_used, id);
          evictable_bytes += e.bytes;
        }
      }
      if (free_bytes + evictable_bytes < needed) {
        throw Error(
            ErrorCategory::out_of_device_memory,
            largest_new ? largest_new->first_use : std::string("device memory"),
            "the scene needs " + std::to_string(needed) + " bytes of device memory (" +
                std::to_string(new_bytes) + " for " + std::to_string(new_count) +
                " new volume(s), " + std::to_string(extra_bytes) + " for buffers) but only " +
                std::to_string(free_bytes) + " bytes are free (of " + std::to_string(total_bytes) +
                "; " + std::to_string(evictable_bytes) +
                " more held by volumes this scene does not use); resident volumes are unchanged");
      }
      std::sort(evictable.begin(), evictable.end());
      VOLREN_CUDA_CHECK(cudaStreamSynchronize(stream_));  // no queued work may still read them
      for (const auto& [last_used, id] : evictable) {
        if (free_bytes >= needed) break;
        free_bytes += entries_.at(id).bytes;
        entries_.erase(id);  // frees the array and texture
      }
    }
  }

  // 2. Allocate the new volumes, all or none.
  std::vector<std::uint64_t> created;
  try {
    for (const VolumeUse& u : uses) {
      const Volume& v = *u.volume;
      if (entries_.count(v.id())) continue;
      Entry e;
      e.dims = v.dims();
      e.type = v.type();
      e.bytes = v.bytes();
      e.device = DeviceVolume(e.dims, e.type);
      entries_.emplace(v.id(), std::move(e));
      created.push_back(v.id());
    }
  } catch (const Error& err) {
    for (std::uint64_t id : created) entries_.erase(id);
    if (err.category() != ErrorCategory::out_of_device_memory) throw;
    std::size_t free_bytes = 0, total_bytes = 0;
    VOLREN_CUDA_CHECK(cudaMemGetInfo(&free_bytes, &total_bytes));
    throw Error(ErrorCategory::out_of_device_memory,
                largest_new ? largest_new->first_use : std::string("device memory"),
                "allocating " + std::to_string(new_bytes) + " bytes for " +
                    std::to_string(new_count) + " new volume(s) failed with " +
                    std::to_string(free_bytes) + " bytes free (" + err.what() + ")");
  }

  // 3. Upload what is not resident at its current version.
  for (const VolumeUse& u : uses) {
    const Volume& v = *u.volume;
    Entry& e = entries_.at(v.id());
    e.roles = u.roles;
    e.last_used = frame_;
    if (e.valid && e.version == v.version()) continue;
    const Box whole{Dims{0, 0, 0}, e.dims};
    Box box = whole;
    if (e.valid) {
      if (const std::optional<Box> changed = v.changed_since(e.version)) {
        box = *changed;
        // Clamp defensively: the array is exactly the volume's dims.
        box.origin.x = std::min(box.origin.x, e.dims.x);
        box.origin.y = std::min(box.origin.y, e.dims.y);
        box.origin.z = std::min(box.origin.z, e.dims.z);
        box.extent.x = std::min(box.extent.x, e.dims.x - box.origin.x);
        box.extent.y = std::min(box.extent.y, e.dims.y - box.origin.y);
        box.extent.z = std::min(box.extent.z, e.dims.z - box.origin.z);
      }
    }
    e.valid = false;  // until the copy is queued completely
    const std::size_t bytes = staging_.upload(v, box, e.device.array(), stream_);
    if (bytes > 0) {
      ++upload_count_;
      upload_bytes_ += bytes;
    }
    e.version = v.version();
    e.valid = true;
  }
}

cudaTextureObject_t DeviceCache::texture(std::uint64_t id) const {
  const auto it = entries_.find(id);
  if (it == entries_.end() || !it->second.valid) {
    throw Error(ErrorCategory::internal, "volume " + std::to_string(id), "is not resident");
  }
  return it->second.device.texture();
}

cudaArray_t DeviceCache::array(std::uint64_t id) const {
  const auto it = entries_.find(id);
  if (it == entries_.end() || !it->second.valid) {
    throw Error(ErrorCategory::internal, "volume " + std::to_string(id), "is not resident");
  }
  return it->second.device.array();
}

void DeviceCache::fill_report(MemoryReport& report) const {
  for (const auto& [id, e] : entries_) {
    ResidentVolume r;
    r.id = id;
    r.version = e.version;
    r.dims = e.dims;
    r.type = e.type;
    r.bytes = e.bytes;
    r.roles = e.roles;
    report.volumes.push_back(std::move(r));
    report.resident_bytes += e.bytes;
  }
  report.buffer_bytes += staging_.bytes();
  report.resident_bytes += staging_.bytes();
  report.upload_count = upload_count_;
  report.upload_bytes = upload_bytes_;
}

void DeviceCache::release() noexcept {
  // Copies still reading staging memory or writing arrays must finish first.
  VOLREN_CUDA_CHECK_NOTHROW(cudaStreamSynchronize(stream_));
  entries_.clear();
  staging_.release();
}

}  // namespace volren::cuda
