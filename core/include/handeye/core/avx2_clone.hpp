#pragma once
// On x86-64 a function marked with this is compiled twice, for the baseline and for AVX2, and the
// loader picks the clone for the CPU: four doubles per vector instruction in the loops that
// vectorize, three-operand encodings (fewer register copies) everywhere. Neither clone uses FMA
// (avx2 does not imply it) and neither reorders floating-point operations, so both give the same
// bits.
#if defined(__x86_64__) && defined(__GNUC__)
#define HANDEYE_AVX2_CLONE [[gnu::target_clones("avx2", "default")]]
#else
#define HANDEYE_AVX2_CLONE
#endif
