#pragma once
// PTV_DEM_VECTOR_CLONES: one copy of a hot loop per instruction set (AVX-512,
// AVX2, baseline x86-64), chosen at load time by GCC's function
// multi-versioning, so no -march is needed; all copies give the same bits
// (the module is compiled with -ffp-contract=off: no fused multiply-adds).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PTV_DEM_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PTV_DEM_VECTOR_CLONES
#endif
