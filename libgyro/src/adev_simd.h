// adev_simd.h (internal): what the Allan deviation's kernels share: the
// 8-wide vector type and the x86-64 clones they are compiled for.
#pragma once

// The kernels use 8-wide vectors (GCC/Clang vector extension). On x86-64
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
}  // namespace gyro::detail
