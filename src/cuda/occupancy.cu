// GPU construction of the occupancy grid; see occupancy.cuh.
#include "cuda/occupancy.cuh"

#include <string>

#include "cuda/cuda_check.hpp"
#include "volren/error.hpp"

namespace volren::cuda {
namespace {

// Cells are larger than the host's (core::kCellVoxels): on the GPU a cell
// crossing (a dependent load and the exit computation) costs more than the
// texture fetches it saves for small cells. Any cell size is exact: the
// iterator reads it from OccupancyGrid::cells_per_q.
constexpr int kCell = 16;     // voxels per cell side on the GPU
constexpr int kDilation = 2;  // voxels; as core::build_occupancy
constexpr int kSub = kCell / kDilation;
static_assert(kCell % kDilation == 0);

/// One thread per sub-cell of kDilation^3 voxels: is any voxel non-zero?
__global__ void mark_sub_cells(cudaTextureObject_t voxels, int nx, int ny, int nz, int sx, int sy,
                               int sz, std::uint8_t* sub) {
  const int x = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int y = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  const int z = static_cast<int>(blockIdx.z);
  if (x >= sx || y >= sy || z >= sz) return;
  bool any = false;
  for (int k = z * kDilation; k < min((z + 1) * kDilation, nz); ++k)
    for (int j = y * kDilation; j < min((y + 1) * kDilation, ny); ++j)
      for (int i = x * kDilation; i < min((x + 1) * kDilation, nx); ++i)
        any |= tex3D<float>(voxels, i + 0.5f, j + 0.5f, k + 0.5f) != 0.0f;
  sub[x + static_cast<std::size_t>(sx) * (y + static_cast<std::size_t>(sy) * z)] = any;
}

/// One thread per cell: any flagged sub-cell in the cell or one sub-cell around it.
__global__ void dilate_cells(const std::uint8_t* sub, int sx, int sy, int sz, int mx, int my,
                             int mz, std::uint8_t* cells) {
  const int cx = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int cy = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  const int cz = static_cast<int>(blockIdx.z);
  if (cx >= mx || cy >= my || cz >= mz) return;
  std::uint8_t any = 0;
  for (int z = max(cz * kSub - 1, 0); z <= min((cz + 1) * kSub, sz - 1); ++z)
    for (int y = max(cy * kSub - 1, 0); y <= min((cy + 1) * kSub, sy - 1); ++y)
      for (int x = max(cx * kSub - 1, 0); x <= min((cx + 1) * kSub, sx - 1); ++x)
        any |= sub[x + static_cast<std::size_t>(sx) * (y + static_cast<std::size_t>(sy) * z)];
  cells[cx + static_cast<std::size_t>(mx) * (cy + static_cast<std::size_t>(my) * cz)] = any;
}

int cells_along(std::size_t n) { return static_cast<int>((n + kCell - 1) / kCell); }

}  // namespace

std::size_t DeviceOccupancy::bytes_for(Dims n) {
  const std::size_t mx = cells_along(n.x), my = cells_along(n.y), mz = cells_along(n.z);
  const std::size_t sub = static_cast<std::size_t>(kSub) * kSub * kSub;
  return mx * my * mz * (1 + sub);
}

void DeviceOccupancy::build(std::uint64_t id, std::uint64_t version, cudaArray_t array, Dims n,
                            cudaStream_t stream) {
  if (id == id_ && version == version_ && array == source_ && cells_ != nullptr) return;
  if (!(n == dims_) || cells_ == nullptr) {
    release();
    const std::size_t need = bytes_for(n);
    std::size_t free_bytes = 0, total_bytes = 0;
    VOLREN_CUDA_CHECK(cudaMemGetInfo(&free_bytes, &total_bytes));
    if (need > free_bytes) {
      throw Error(ErrorCategory::out_of_device_memory, "occupancy grid",
                  "needs " + std::to_string(need) + " bytes of device memory but only " +
                      std::to_string(free_bytes) + " are free");
    }
    mx_ = cells_along(n.x);
    my_ = cells_along(n.y);
    mz_ = cells_along(n.z);
    cell_bytes_ = static_cast<std::size_t>(mx_) * my_ * mz_;
    sub_bytes_ = cell_bytes_ * kSub * kSub * kSub;
    VOLREN_CUDA_CHECK_ALLOC(cudaMalloc(&cells_, cell_bytes_));
    VOLREN_CUDA_CHECK_ALLOC(cudaMalloc(&sub_, sub_bytes_));
    dims_ = n;
  }
  {
    // A fresh texture per build: the array may have been reallocated since
    // (same version after an eviction). The previous build's kernels are done:
    // every render() ends with a stream synchronize.
    if (point_texture_) VOLREN_CUDA_CHECK(cudaDestroyTextureObject(point_texture_));
    point_texture_ = 0;
    cudaResourceDesc res{};
    res.resType = cudaResourceTypeArray;
    res.res.array.array = array;
    cudaTextureDesc tex{};
    tex.addressMode[0] = tex.addressMode[1] = tex.addressMode[2] = cudaAddressModeClamp;
    tex.filterMode = cudaFilterModePoint;  // exact voxel values, no weights
    tex.readMode = cudaReadModeNormalizedFloat;  // ignored for float; 0 stays 0 for uint
    tex.normalizedCoords = 0;
    cudaChannelFormatDesc fmt{};
    cudaExtent extent{};
    unsigned flags = 0;
    VOLREN_CUDA_CHECK(cudaArrayGetInfo(&fmt, &extent, &flags, array));
    if (fmt.f == cudaChannelFormatKindFloat) tex.readMode = cudaReadModeElementType;
    VOLREN_CUDA_CHECK(cudaCreateTextureObject(&point_texture_, &res, &tex, nullptr));
    source_ = array;
  }
  const int sx = mx_ * kSub, sy = my_ * kSub, sz = mz_ * kSub;
  const dim3 block(32, 8);
  const dim3 sub_grid((sx + 31) / 32, (sy + 7) / 8, sz);
  mark_sub_cells<<<sub_grid, block, 0, stream>>>(point_texture_, static_cast<int>(n.x),
                                                 static_cast<int>(n.y), static_cast<int>(n.z), sx,
                                                 sy, sz, sub_);
  VOLREN_CUDA_CHECK_LAUNCH("mark_sub_cells");
  const dim3 cell_grid((mx_ + 31) / 32, (my_ + 7) / 8, mz_);
  dilate_cells<<<cell_grid, block, 0, stream>>>(sub_, sx, sy, sz, mx_, my_, mz_, cells_);
  VOLREN_CUDA_CHECK_LAUNCH("dilate_cells");
  id_ = id;
  version_ = version;
  ++builds_;
}

core::OccupancyGrid DeviceOccupancy::grid() const {
  core::OccupancyGrid g;
  g.occupied = cells_;
  g.mx = mx_;
  g.my = my_;
  g.mz = mz_;
  g.cells_per_q = {static_cast<float>(dims_.x) / kCell,
                   static_cast<float>(dims_.y) / kCell,
                   static_cast<float>(dims_.z) / kCell};
  return g;
}

void DeviceOccupancy::release() noexcept {
  if (point_texture_) VOLREN_CUDA_CHECK_NOTHROW(cudaDestroyTextureObject(point_texture_));
  if (cells_) VOLREN_CUDA_CHECK_NOTHROW(cudaFree(cells_));
  if (sub_) VOLREN_CUDA_CHECK_NOTHROW(cudaFree(sub_));
  point_texture_ = 0;
  cells_ = sub_ = nullptr;
  source_ = nullptr;
  cell_bytes_ = sub_bytes_ = 0;
  dims_ = {0, 0, 0};
  id_ = version_ = 0;
}

}  // namespace volren::cuda
