// Where the vector kernels are compiled (x86-64 with GCC or Clang: AVX2 and
// FMA, each kernel marked with TETFLOW_AVX2 and chosen at run time) and
// whether they run (UsesAVX2: the processor has them and TETFLOW_NO_SIMD is
// not set; then every stage takes its scalar code).

#ifndef tetflowSIMD_h
#define tetflowSIMD_h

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
}

#endif
