// adev_simd.h (internal): what the Allan deviation's kernels share: the
// vector types and the x86-64 clones they are compiled for.
#pragma once

// The kernels use 4- and 8-wide vectors (GCC/Clang vector extension): 4-wide
// is one AVX2 register, which GCC keeps in registers where it spilled the
// 8-wide pairs to the stack (adev_kernel.cpp). On x86-64
// they are also compiled for x86-64-v3 (AVX2 + FMA) and x86-64-v4 (AVX-512)
// and picked at load time (ifunc), since the project's flags target baseline
// x86-64; their sources are compiled with -ffp-contract=fast, so those clones
// fuse d * d + acc (the baseline has no FMA and is unchanged).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define GYRO_ALLAN_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
#endif
#ifndef GYRO_ALLAN_CLONES
#define GYRO_ALLAN_CLONES
#endif

namespace gyro::detail {
typedef double v8d __attribute__((vector_size(64)));  // NOLINT: GNU vector extension
typedef double v4d __attribute__((vector_size(32)));  // NOLINT: one AVX2 register
}  // namespace gyro::detail
