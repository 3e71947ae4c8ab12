// The CUDA backend's cache of transfer tables (transfer_tables.cuh).
#include "cuda/cuda_check.hpp"
#include "cuda/transfer_tables.cuh"

namespace volren::cuda {

void TransferTables::free_table(Table& t) noexcept {
  if (t.texture) VOLREN_CUDA_CHECK_NOTHROW(cudaDestroyTextureObject(t.texture));
  if (t.array) VOLREN_CUDA_CHECK_NOTHROW(cudaFreeArray(t.array));
  t.texture = 0;
  t.array = nullptr;
}

void TransferTables::begin_frame() {
  ++frame_;
  for (auto it = tables_.begin(); it != tables_.end();) {
    if (it->second.last_used + 1 < frame_) {
      free_table(it->second);
      it = tables_.erase(it);
    } else {
      ++it;
    }
  }
}

cudaTextureObject_t TransferTables::texture(std::uint64_t hash, const float* data, int entries,
                                            int channels, cudaStream_t stream) {
  const std::uint64_t key = hash * 8u + static_cast<std::uint64_t>(channels);
  if (auto it = tables_.find(key); it != tables_.end()) {
    it->second.last_used = frame_;
    return it->second.texture;
  }
  Table t;
  const cudaChannelFormatDesc desc =
      channels == 4 ? cudaCreateChannelDesc<float4>() : cudaCreateChannelDesc<float>();
  const std::size_t row = static_cast<std::size_t>(entries) * channels * sizeof(float);
  VOLREN_CUDA_CHECK_ALLOC(cudaMallocArray(&t.array, &desc, static_cast<std::size_t>(entries), 0));
  try {
    VOLREN_CUDA_CHECK(
        cudaMemcpy2DToArrayAsync(t.array, 0, 0, data, row, row, 1, cudaMemcpyHostToDevice, stream));
    // The source is pageable host memory owned by the map: wait until it has been read.
    VOLREN_CUDA_CHECK(cudaStreamSynchronize(stream));
    cudaResourceDesc res{};
    res.resType = cudaResourceTypeArray;
    res.res.array.array = t.array;
    cudaTextureDesc tex{};
    for (auto& mode : tex.addressMode) mode = cudaAddressModeClamp;
    tex.filterMode = cudaFilterModeLinear;
    tex.readMode = cudaReadModeElementType;
    tex.normalizedCoords = 1;
    VOLREN_CUDA_CHECK(cudaCreateTextureObject(&t.texture, &res, &tex, nullptr));
  } catch (...) {
    free_table(t);
    throw;
  }
  t.bytes = row;
  t.last_used = frame_;
  ++upload_count_;
  upload_bytes_ += row;
  return tables_.emplace(key, t).first->second.texture;
}

std::size_t TransferTables::bytes() const {
  std::size_t b = 0;
  for (const auto& [key, t] : tables_) b += t.bytes;
  return b;
}

void TransferTables::release() noexcept {
  for (auto& [key, t] : tables_) free_table(t);
  tables_.clear();
}

}  // namespace volren::cuda
