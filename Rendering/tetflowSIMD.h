// Where the vector kernels are compiled (x86-64 with GCC or Clang: AVX2 and
// FMA, each kernel marked with TETFLOW_AVX2 and chosen at run time) and
// whether they run (UsesAVX2: the processor has them and TETFLOW_NO_SIMD is
// not set; then every stage takes its scalar code).

#ifndef tetflowSIMD_h
#define tetflowSIMD_h

#include <cstdint>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define TETFLOW_AVX2_PATH 1
#define TETFLOW_AVX2 __attribute__((target("avx2,fma")))
#endif

// For the helpers shared by a scalar and an AVX2 kernel: inlined into each,
// so that each compiles them with its own instructions.
#if defined(__GNUC__) || defined(__clang__)
#define TETFLOW_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define TETFLOW_ALWAYS_INLINE inline
#endif

namespace tetflow
{
/** Whether the AVX2 kernels run on this processor (decided once). */
bool UsesAVX2();

#ifdef TETFLOW_AVX2_PATH
/** Lane permutations that move the lanes set in an 8-bit mask to the front
 *  (the others after them as lane 0): AVX2 has no compress instruction, so
 *  _mm256_permutevar8x32 with Lanes[mask] packs the lanes a mask keeps. */
struct LaneCompressTable
{
  alignas(32) int32_t Lanes[256][8];
  LaneCompressTable();
};
extern const LaneCompressTable LaneCompress;
#endif
}

#endif
