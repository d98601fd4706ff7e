#pragma once
// Which vector instructions this CPU runs, for the rasterizer's blends and the encoder's YUV
// conversion, which pick their loops at run time: one binary serves every x86-64 CPU. A function
// marked WARPREEL_AVX2 or WARPREEL_AVX512 is compiled for those instructions and may only be
// called after HasAvx2() or HasAvx512() said yes. On other CPUs and compilers neither is defined.
#if defined(__x86_64__)

#define WARPREEL_AVX2 __attribute__((target("avx2")))
#define WARPREEL_AVX512 __attribute__((target("avx2,avx512f,avx512bw,avx512vl")))

namespace warpreel::cpu {

/// True when this CPU runs AVX2.
inline bool HasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

/// True when this CPU runs AVX-512 with byte and word lanes and 256-bit forms (BW, VL).
inline bool HasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
  return has;
}

}  // namespace warpreel::cpu
#endif
