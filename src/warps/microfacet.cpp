#include "warps/microfacet.h"
#include "math/per_thread.h"

#include <bit>
#include <cstdint>
#include <vector>

namespace warpreel {

void GgxNdf::SampleEach(const double* u, int stride, int n, const WarpParams& params, Vec3* out) {
  const TrowbridgeReitz<double> lobe{params.scalar(kAlphaXSlot), params.scalar(kAlphaYSlot)};
  // Point i's u1 (its bits: -0 is not 0 to sin) and SinCos2Pi of it, from this thread's last call;
  // not for the millions of points a check draws (24 bytes a point would stay with the thread)
  constexpr int kMaxKept = 1 << 18;
  if (n > kMaxKept) {
    for (int i = 0; i < n; ++i) {
      const double* ui = u + std::size_t(i) * stride;
      out[i] = lobe.SampleWm(Vec2(ui[0], ui[1]));
    }
    return;
  }
  std::vector<std::uint64_t>& kept_u1 =
      PerThread<std::vector<std::uint64_t>, struct KeptU1Scratch>();
  std::vector<Vec2>& kept = PerThread<std::vector<Vec2>, struct KeptScratch>();
  if (kept.size() < std::size_t(n)) {
    kept_u1.resize(n, ~std::uint64_t{0});  // a NaN's bits: no uniform has them
    kept.resize(n);
  }
  for (int i = 0; i < n; ++i) {
    const double* ui = u + std::size_t(i) * stride;
    const auto bits = std::bit_cast<std::uint64_t>(ui[0]);
    if (kept_u1[i] != bits) kept_u1[i] = bits, kept[i] = SinCos2Pi(ui[0]);
    out[i] = lobe.SampleWmAt(kept[i], ui[1]);
  }
}

}  // namespace warpreel
