// Compile-time configuration shared by host and device code.
//
// VOLREN_HD marks functions that run on both the CPU and the GPU: it becomes
// `__host__ __device__` when the translation unit is compiled by nvcc and is
// empty otherwise, so the same source is the one integrator for both backends.
#pragma once

#if defined(__CUDACC__)
#define VOLREN_HD __host__ __device__
#define VOLREN_HD_INLINE __host__ __device__ __forceinline__
#else
#define VOLREN_HD
#if defined(__GNUC__)
#define VOLREN_HD_INLINE inline __attribute__((always_inline))
#else
#define VOLREN_HD_INLINE inline
#endif
#endif
