// GPU construction of the occupancy grid; see occupancy.cuh.
#include "cuda/occupancy.cuh"

#include <string>

#include "cuda/cuda_check.hpp"
#include "volren/error.hpp"

namespace volren::cuda {
namespace {

// Cells are larger than the host's (DeviceOccupancy::kCellVoxels). Any cell
// size is exact: the iterator reads it from OccupancyGrid::cells_per_q.
constexpr int kCell = DeviceOccupancy::kCellVoxels;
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

/// One block per cell: do all its voxels hold the value of its first one,
/// and is that finite? (A NaN voxel compares unequal, so it is never.)
__global__ void constant_cells(cudaTextureObject_t voxels, int nx, int ny, int nz, int mx, int my,
                               std::uint8_t* constant, float* value) {
  const int cell = static_cast<int>(blockIdx.x);
  const int cx = cell % mx, cy = (cell / mx) % my, cz = cell / (mx * my);
  const int x0 = cx * kCell, y0 = cy * kCell, z0 = cz * kCell;
  const int sx = min(kCell, nx - x0), sy = min(kCell, ny - y0), sz = min(kCell, nz - z0);
  const float first = tex3D<float>(voxels, x0 + 0.5f, y0 + 0.5f, z0 + 0.5f);
  bool same = isfinite(first);
  for (int v = static_cast<int>(threadIdx.x); v < sx * sy * sz && same; v += blockDim.x) {
    const int i = v % sx, j = (v / sx) % sy, k = v / (sx * sy);
    same = tex3D<float>(voxels, x0 + i + 0.5f, y0 + j + 0.5f, z0 + k + 0.5f) == first;
  }
  same = __syncthreads_and(same) != 0;
  if (threadIdx.x == 0) {
    constant[cell] = same;
    value[cell] = first;
  }
}

/// One thread per cell: kUniformCell where the cell and every cell around it
/// (one each way, within the grid) are constant with one positive value.
__global__ void mark_uniform_cells(const std::uint8_t* constant, const float* value, int mx,
                                   int my, int mz, std::uint8_t* cells, float* uniform) {
  const int cx = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int cy = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  const int cz = static_cast<int>(blockIdx.z);
  if (cx >= mx || cy >= my || cz >= mz) return;
  const std::size_t c = cx + static_cast<std::size_t>(mx) * (cy + static_cast<std::size_t>(my) * cz);
  const float v = value[c];
  bool same = constant[c] && v > 0.0f;
  for (int z = max(cz - 1, 0); z <= min(cz + 1, mz - 1) && same; ++z)
    for (int y = max(cy - 1, 0); y <= min(cy + 1, my - 1) && same; ++y)
      for (int x = max(cx - 1, 0); x <= min(cx + 1, mx - 1) && same; ++x) {
        const std::size_t o = x + static_cast<std::size_t>(mx) * (y + static_cast<std::size_t>(my) * z);
        same = constant[o] && value[o] == v;
      }
  if (same) cells[c] = core::kUniformCell;
  uniform[c] = same ? v : 0.0f;
}

int cells_along(std::size_t n) { return static_cast<int>((n + kCell - 1) / kCell); }

}  // namespace

std::size_t DeviceOccupancy::bytes_for(Dims n, bool uniform) {
  const std::size_t mx = cells_along(n.x), my = cells_along(n.y), mz = cells_along(n.z);
  const std::size_t sub = static_cast<std::size_t>(kSub) * kSub * kSub;
  return mx * my * mz * (1 + sub + (uniform ? 1 + 2 * sizeof(float) : 0));
}

void DeviceOccupancy::build(std::uint64_t id, std::uint64_t version, cudaArray_t array, Dims n,
                            bool uniform, cudaStream_t stream) {
  if (id == id_ && version == version_ && array == source_ && cells_ != nullptr) return;
  if (!(n == dims_) || cells_ == nullptr || uniform != (uniform_ != nullptr)) {
    release();
    const std::size_t need = bytes_for(n, uniform);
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
    if (uniform) {
      VOLREN_CUDA_CHECK_ALLOC(cudaMalloc(&constant_, cell_bytes_));
      VOLREN_CUDA_CHECK_ALLOC(cudaMalloc(&value_, cell_bytes_ * sizeof(float)));
      VOLREN_CUDA_CHECK_ALLOC(cudaMalloc(&uniform_, cell_bytes_ * sizeof(float)));
    }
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
  if (uniform_) {
    constant_cells<<<static_cast<unsigned int>(cell_bytes_), 128, 0, stream>>>(
        point_texture_, static_cast<int>(n.x), static_cast<int>(n.y), static_cast<int>(n.z), mx_,
        my_, constant_, value_);
    VOLREN_CUDA_CHECK_LAUNCH("constant_cells");
    mark_uniform_cells<<<cell_grid, block, 0, stream>>>(constant_, value_, mx_, my_, mz_, cells_,
                                                        uniform_);
    VOLREN_CUDA_CHECK_LAUNCH("mark_uniform_cells");
  }
  id_ = id;
  version_ = version;
  ++builds_;
}

core::OccupancyGrid DeviceOccupancy::grid() const {
  core::OccupancyGrid g;
  g.occupied = cells_;
  g.uniform = uniform_;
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
  if (constant_) VOLREN_CUDA_CHECK_NOTHROW(cudaFree(constant_));
  if (value_) VOLREN_CUDA_CHECK_NOTHROW(cudaFree(value_));
  if (uniform_) VOLREN_CUDA_CHECK_NOTHROW(cudaFree(uniform_));
  point_texture_ = 0;
  cells_ = sub_ = constant_ = nullptr;
  value_ = uniform_ = nullptr;
  source_ = nullptr;
  cell_bytes_ = sub_bytes_ = 0;
  dims_ = {0, 0, 0};
  id_ = version_ = 0;
}

}  // namespace volren::cuda
