// The empty-space occupancy grid (core/empty_space.hpp) built on the GPU.
//
// For each absorption volume the backend keeps a grid of kCellVoxels^3 cells
// marking where any voxel within core::kDilation voxels is non-zero. It is
// built from the resident cudaArray by two kernels (sub-cell flags, then the
// dilation into cells) whenever the volume's version changes, and read by the
// integrator's SkipEmptySpace iterator. The skip is exact: skipped samples
// have a == 0. Two more kernels mark the uniform cells (one non-zero value
// over the cell and its neighbours). Each kernel evaluates one rule of
// core/occupancy.hpp per sub-cell or cell, the rules the host builder uses.
#pragma once

#include <cuda_runtime.h>

#include <cstdint>

#include "core/empty_space.hpp"
#include "volren/volume.hpp"

namespace volren::cuda {

class DeviceOccupancy {
 public:
  /// Voxels per cell side on the GPU (the host's core::kCellVoxels is 4): a
  /// cell crossing (a dependent load and the exit computation) costs more
  /// than the texture fetches small cells would save. Any size >= 3 is exact.
  static constexpr int kCellVoxels = 16;

  DeviceOccupancy() = default;
  ~DeviceOccupancy() { release(); }
  DeviceOccupancy(const DeviceOccupancy&) = delete;
  DeviceOccupancy& operator=(const DeviceOccupancy&) = delete;

  /// Device bytes build() needs for a volume of dims n (cells plus sub-cells,
  /// and the uniform-cell buffers when `uniform`).
  static std::size_t bytes_for(Dims n, bool uniform);

  /// (Re)builds the grid from `array` (the volume's voxels, dims n) on `stream`
  /// unless it already describes (id, version); with `uniform`, uniform cells
  /// are marked too. Buffers are reused when the dims do not change.
  void build(std::uint64_t id, std::uint64_t version, cudaArray_t array, Dims n, bool uniform,
             cudaStream_t stream);

  core::OccupancyGrid grid() const;
  std::size_t bytes() const { return cells_ ? bytes_for(dims_, uniform_ != nullptr) : 0; }
  std::uint64_t builds() const { return builds_; }
  void release() noexcept;

 private:
  std::uint64_t id_ = 0;
  std::uint64_t version_ = 0;
  cudaArray_t source_ = nullptr;
  cudaTextureObject_t point_texture_ = 0;  ///< exact voxel reads of source_
  float point_scale_ = 1.0f;               ///< normalized integer reads -> stored units
  Dims dims_{0, 0, 0};
  int mx_ = 0, my_ = 0, mz_ = 0;
  std::uint8_t* cells_ = nullptr;
  std::uint8_t* sub_ = nullptr;
  std::uint8_t* constant_ = nullptr;  ///< per cell: its voxels hold one finite value
  float* value_ = nullptr;            ///< per cell: its first voxel, as sampled
  float* uniform_ = nullptr;          ///< per cell: the value of a kUniformCell
  std::size_t cell_bytes_ = 0;
  std::size_t sub_bytes_ = 0;
  std::uint64_t builds_ = 0;
};

}  // namespace volren::cuda
