// GPU construction of the occupancy grid; see occupancy.cuh.
#include <string>

#include "core/occupancy.hpp"
#include "cuda/cuda_check.hpp"
#include "cuda/occupancy.cuh"
#include "volren/error.hpp"

namespace volren::cuda {
namespace {

// Cells are larger than the host's (DeviceOccupancy::kCellVoxels). Any cell
// size is exact: the iterator reads it from OccupancyGrid::cells_per_q.
constexpr int kCell = DeviceOccupancy::kCellVoxels;
constexpr int kSub = kCell / core::kDilation;

/// Voxel (i, j, k) of the volume as sampled (stored units), through a point-filtered texture
/// whose integer reads are normalized and multiplied back by `scale` (the type's maximum).
struct TextureVoxels {
  cudaTextureObject_t texture;
  float scale;
  __device__ float operator()(int i, int j, int k) const {
    return scale * tex3D<float>(texture, i + 0.5f, j + 0.5f, k + 0.5f);
  }
};

/// Element (x, y, z) of a per-cell (or per-sub-cell) buffer of an mx * my * ... grid.
template <class T>
struct GridAt {
  const T* data;
  int mx, my;
  __device__ T operator()(int x, int y, int z) const {
    return data[x + static_cast<std::size_t>(mx) * (y + static_cast<std::size_t>(my) * z)];
  }
};

/// One thread per sub-cell: core::sub_cell_occupied.
__global__ void mark_sub_cells(cudaTextureObject_t voxels, int nx, int ny, int nz, int sx, int sy,
                               int sz, std::uint8_t* sub) {
  const int x = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int y = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  const int z = static_cast<int>(blockIdx.z);
  if (x >= sx || y >= sy || z >= sz) return;
  sub[x + static_cast<std::size_t>(sx) * (y + static_cast<std::size_t>(sy) * z)] =
      core::sub_cell_occupied(TextureVoxels{voxels, 1.0f}, x, y, z, nx, ny, nz);
}

/// One thread per cell: core::cell_occupied, the dilation.
__global__ void dilate_cells(const std::uint8_t* sub, int sx, int sy, int sz, int mx, int my,
                             int mz, std::uint8_t* cells) {
  const int cx = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int cy = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  const int cz = static_cast<int>(blockIdx.z);
  if (cx >= mx || cy >= my || cz >= mz) return;
  const bool occupied =
      core::cell_occupied<kCell>(GridAt<std::uint8_t>{sub, sx, sy}, cx, cy, cz, sx, sy, sz);
  cells[cx + static_cast<std::size_t>(mx) * (cy + static_cast<std::size_t>(my) * cz)] =
      occupied ? core::kOccupiedCell : core::kEmptyCell;
}

/// One block per cell, one lane of core::block_matches_first per thread: core::constant_cell.
__global__ void constant_cells(cudaTextureObject_t voxels, float scale, int nx, int ny, int nz,
                               int mx, int my, std::uint8_t* constant, float* value) {
  const int cell = static_cast<int>(blockIdx.x);
  const int cx = cell % mx, cy = (cell / mx) % my, cz = cell / (mx * my);
  const core::VoxelBlock b = core::voxel_block(cx, cy, cz, kCell, nx, ny, nz);
  const TextureVoxels voxel{voxels, scale};
  const bool lane_matches = core::block_matches_first(voxel, b, static_cast<int>(threadIdx.x),
                                                      static_cast<int>(blockDim.x));
  const bool matches = __syncthreads_and(lane_matches) != 0;
  if (threadIdx.x == 0) {
    const float first = voxel(b.x0, b.y0, b.z0);
    constant[cell] = core::constant_cell(matches, first);
    value[cell] = first;
  }
}

/// One thread per cell: core::cell_uniform, the uniform-cell ring.
__global__ void mark_uniform_cells(const std::uint8_t* constant, const float* value, int mx, int my,
                                   int mz, std::uint8_t* cells, float* uniform) {
  const int cx = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int cy = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  const int cz = static_cast<int>(blockIdx.z);
  if (cx >= mx || cy >= my || cz >= mz) return;
  const std::size_t c =
      cx + static_cast<std::size_t>(mx) * (cy + static_cast<std::size_t>(my) * cz);
  const bool same = core::cell_uniform(GridAt<std::uint8_t>{constant, mx, my},
                                       GridAt<float>{value, mx, my}, cx, cy, cz, mx, my, mz);
  if (same) cells[c] = core::kUniformCell;
  uniform[c] = same ? value[c] : 0.0f;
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
    tex.filterMode = cudaFilterModePoint;        // exact voxel values, no weights
    tex.readMode = cudaReadModeNormalizedFloat;  // ignored for float; 0 stays 0 for uint
    tex.normalizedCoords = 0;
    cudaChannelFormatDesc fmt{};
    cudaExtent extent{};
    unsigned flags = 0;
    VOLREN_CUDA_CHECK(cudaArrayGetInfo(&fmt, &extent, &flags, array));
    if (fmt.f == cudaChannelFormatKindFloat) tex.readMode = cudaReadModeElementType;
    point_scale_ = fmt.f == cudaChannelFormatKindFloat ? 1.0f : (fmt.x == 8 ? 255.0f : 65535.0f);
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
        point_texture_, point_scale_, static_cast<int>(n.x), static_cast<int>(n.y),
        static_cast<int>(n.z), mx_, my_, constant_, value_);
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
  g.cells_per_q = {static_cast<float>(dims_.x) / kCell, static_cast<float>(dims_.y) / kCell,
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
