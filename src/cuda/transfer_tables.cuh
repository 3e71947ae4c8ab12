// The transfer tables of the CUDA backend (docs/transfer.md): each baked map as a 1-D cudaArray
// (float4 for a colormap, float for an opacity curve) and a texture object with normalized
// coordinates, linear filtering and clamp addressing, cached by the table's content
// (Colormap::content_hash, OpacityCurve::content_hash): changing a map uploads only that map,
// and the volumes are not touched.
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace volren::cuda {

class TransferTables {
 public:
  TransferTables() = default;
  ~TransferTables() { release(); }
  TransferTables(const TransferTables&) = delete;
  TransferTables& operator=(const TransferTables&) = delete;

  /// Starts a frame: tables not used by the frame are freed at the next begin_frame().
  void begin_frame();
  /// The texture of the table with `hash` holding `entries` entries of `channels` (1 or 4)
  /// floats from `data`, uploaded on `stream` unless it is resident. Throws Error.
  cudaTextureObject_t texture(std::uint64_t hash, const float* data, int entries, int channels,
                              cudaStream_t stream);

  std::size_t bytes() const;
  std::size_t count() const { return tables_.size(); }
  std::uint64_t upload_count() const { return upload_count_; }
  std::uint64_t upload_bytes() const { return upload_bytes_; }
  void release() noexcept;

 private:
  struct Table {
    cudaArray_t array = nullptr;
    cudaTextureObject_t texture = 0;
    std::size_t bytes = 0;
    std::uint64_t last_used = 0;
  };
  static void free_table(Table& t) noexcept;
  std::map<std::uint64_t, Table> tables_;  ///< by (content hash, channels)
  std::uint64_t frame_ = 0;
  std::uint64_t upload_count_ = 0;
  std::uint64_t upload_bytes_ = 0;
};

}  // namespace volren::cuda
