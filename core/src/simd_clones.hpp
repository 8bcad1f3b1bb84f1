#pragma once
// OMNIDWA_SIMD_CLONES: compile a batch function three times, for AVX-512 (F), AVX2 and the
// baseline x86-64 (SSE2), and pick one at load time (GCC target_clones). Every clone performs
// the same IEEE operations (the build uses -ffp-contract=off, and neither target enables FMA:
// GCC's avx512f implies avx2, not fma), so results are the same doubles on every machine; only
// the vector width differs. Private to core/src.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(OMNIDWA_NO_SIMD_CLONES)
#define OMNIDWA_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define OMNIDWA_SIMD_CLONES
#endif
