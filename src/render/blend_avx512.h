#pragma once
// Premultiplied "over" (OverByte's integers) on 32 bytes at a time, widened to 16-bit words in
// one 512-bit register, for the dot blitter and the stroke masks. Callers check
// cpu::HasAvx512() before calling any of these; on other CPUs and compilers they are not compiled.
#include "pixels/cpu.h"

#if defined(__x86_64__)
#include <immintrin.h>

#include <cstdint>
#include <cstring>

namespace warpreel::avx512 {

/// Div255 on 32 words, for x <= 255 * 255 (a product of two bytes), in two instructions
/// instead of four: with y = x + 128, Div255's (y + (y >> 8)) >> 8 is floor(m / 256) for the
/// integer m = y + floor(y / 256), and the high word of y * 257 is floor((m + f) / 256) for
/// the fraction f = y / 256 - floor(y / 256) < 1, which reaches no further multiple of 256.
WARPREEL_AVX512 inline __m512i Div255(__m512i x) {
  return _mm512_mulhi_epu16(_mm512_add_epi16(x, _mm512_set1_epi16(128)), _mm512_set1_epi16(257));
}

/// The bytes of mask widened to words (0 where mask is clear; nothing is read there).
WARPREEL_AVX512 inline __m512i Widen(const std::uint8_t* p, __mmask32 mask) {
  return _mm512_cvtepu8_epi16(_mm256_maskz_loadu_epi8(mask, p));
}

/// 32 bytes widened to words.
WARPREEL_AVX512 inline __m512i Widen32(const std::uint8_t* p) {
  return _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
}

/// 16 bytes widened to words, and 16 zero words above them.
WARPREEL_AVX512 inline __m512i Widen16(const std::uint8_t* p) {
  return _mm512_cvtepu8_epi16(
      _mm256_zextsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))));
}

/// Eight pixels' coverage bytes, each spread over its pixel's four words.
WARPREEL_AVX512 inline __m512i Spread8(const std::uint8_t* p) {
  std::int64_t bytes;
  std::memcpy(&bytes, p, 8);
  // both 128-bit lanes hold the eight bytes; each lane spreads four of them
  const __m256i spread =
      _mm256_shuffle_epi8(_mm256_set1_epi64x(bytes),
                          _mm256_setr_epi8(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3,  //
                                           4, 4, 4, 4, 5, 5, 5, 5, 6, 6, 6, 6, 7, 7, 7, 7));
  return _mm512_cvtepu8_epi16(spread);
}

/// Four pixels' coverage bytes spread as Spread8 spreads them, and 16 zero words above them.
WARPREEL_AVX512 inline __m512i Spread4(const std::uint8_t* p) {
  std::int32_t bytes;
  std::memcpy(&bytes, p, 4);
  const __m128i spread = _mm_shuffle_epi8(
      _mm_cvtsi32_si128(bytes), _mm_setr_epi8(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3));
  return _mm512_cvtepu8_epi16(_mm256_zextsi128_si256(spread));
}

/// A premultiplied ARGB32 word's bytes for eight pixels, and its alpha in every word.
struct Color {
  __m512i channel, alpha;
};
WARPREEL_AVX512 inline Color ColorOf(std::uint32_t argb) {
  return {_mm512_cvtepu8_epi16(_mm256_set1_epi32(static_cast<int>(argb))),
          _mm512_set1_epi16(static_cast<short>(argb >> 24))};
}

/// OverByte(d, c, s, a) word by word; kOpaque: a = 255, where Div255(c a) is c exactly.
template <bool kOpaque>
WARPREEL_AVX512 inline __m512i Over(__m512i d, __m512i c, const Color& s) {
  const __m512i ones = _mm512_set1_epi16(255);
  const __m512i keep = kOpaque ? _mm512_sub_epi16(ones, c)
                               : _mm512_sub_epi16(ones, Div255(_mm512_mullo_epi16(c, s.alpha)));
  return _mm512_add_epi16(Div255(_mm512_mullo_epi16(c, s.channel)),
                          Div255(_mm512_mullo_epi16(d, keep)));
}

/// Stores the words (each <= 255) as the bytes of mask.
WARPREEL_AVX512 inline void Store(std::uint8_t* p, __mmask32 mask, __m512i words) {
  _mm512_mask_cvtepi16_storeu_epi8(p, mask, words);
}

}  // namespace warpreel::avx512
#endif
