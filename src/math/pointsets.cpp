#include "math/pointsets.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "math/rng.h"
#include "math/vecmath.h"

namespace warpreel {
namespace {

double Clamp01(double x) { return std::clamp(x, 0.0, OneMinusEpsilon<double>); }

double RadicalInverse(int base, std::uint64_t i) {
  double inv_base = 1.0 / base, factor = inv_base, value = 0;
  while (i > 0) {
    value += static_cast<double>(i % base) * factor;
    i /= base;
    factor *= inv_base;
  }
  return value;
}

// Sobol direction numbers for the first four dimensions (Joe and Kuo 2008, new-joe-kuo-6.21201):
// dimension 1 is van der Corput; the others from their primitive polynomials (s, a, m_i).
struct SobolPoly {
  int s, a;
  std::array<std::uint32_t, 3> m;
};
constexpr SobolPoly kSobolPolys[3] = {{1, 0, {1, 0, 0}}, {2, 1, {1, 3, 0}}, {3, 1, {1, 3, 1}}};

std::array<std::uint32_t, 32> SobolDirections(int dim) {
  std::array<std::uint32_t, 32> v{};
  if (dim == 0) {
    for (int i = 0; i < 32; ++i) v[i] = 1u << (31 - i);
    return v;
  }
  const SobolPoly& poly = kSobolPolys[dim - 1];
  for (int i = 0; i < poly.s; ++i) v[i] = poly.m[i] << (31 - i);
  for (int i = poly.s; i < 32; ++i) {
    v[i] = v[i - poly.s] ^ (v[i - poly.s] >> poly.s);
    for (int k = 1; k < poly.s; ++k)
      if ((poly.a >> (poly.s - 1 - k)) & 1) v[i] ^= v[i - k];
  }
  return v;
}

double Sobol(const std::array<std::uint32_t, 32>& v, std::uint32_t index, std::uint32_t scramble) {
  std::uint32_t x = scramble;
  for (int bit = 0; index; index >>= 1, ++bit)
    if (index & 1) x ^= v[bit];
  return Clamp01(x * 0x1p-32);
}

}  // namespace

PointSet GeneratePoints(Pattern pattern, int count, int dimension, std::uint64_t seed) {
  PointSet set;
  set.dimension = dimension;
  set.u.assign(static_cast<std::size_t>(count) * 4, 0.5);
  Pcg32 rng(seed);
  auto at = [&](int i, int k) -> double& { return set.u[static_cast<std::size_t>(i) * 4 + k]; };
  switch (pattern) {
    case Pattern::Grid:
    case Pattern::Jittered: {
      // Row-major cells of an n x n grid, the last row possibly partial.
      int n = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
      int rows = (count + n - 1) / n;
      std::vector<int> perm(count);
      std::iota(perm.begin(), perm.end(), 0);
      for (int i = count - 1; i > 0; --i) std::swap(perm[i], perm[rng.NextBounded(i + 1)]);
      bool jitter = pattern == Pattern::Jittered;
      for (int pair = 0; pair < (dimension + 1) / 2; ++pair)
        for (int i = 0; i < count; ++i) {
          int cell = pair == 0 ? i : perm[i];
          int cx = cell % n, cy = cell / n;
          double jx = jitter ? rng.NextDouble() : 0.5, jy = jitter ? rng.NextDouble() : 0.5;
          at(i, 2 * pair) = Clamp01((cx + jx) / n);
          at(i, 2 * pair + 1) = Clamp01((cy + jy) / rows);
        }
      break;
    }
    case Pattern::Independent:
      for (int i = 0; i < count; ++i)
        for (int k = 0; k < dimension; ++k) at(i, k) = rng.NextDouble();
      break;
    case Pattern::Halton: {
      constexpr int kBases[4] = {2, 3, 5, 7};
      // A seeded Cranley-Patterson shift, so the seed changes the set but not its structure
      double shift[4];
      for (double& s : shift) s = seed == 0 ? 0.0 : rng.NextDouble();
      for (int i = 0; i < count; ++i)
        for (int k = 0; k < dimension; ++k) {
          double x = RadicalInverse(kBases[k], static_cast<std::uint64_t>(i)) + shift[k];
          at(i, k) = Clamp01(x - std::floor(x));
        }
      break;
    }
    case Pattern::Sobol: {
      // A seeded random digital shift (XOR) keeps the (0, m, 2) net property in base 2
      for (int k = 0; k < dimension; ++k) {
        auto v = SobolDirections(k);
        std::uint32_t scramble = seed == 0 ? 0u : rng.NextU32();
        for (int i = 0; i < count; ++i) at(i, k) = Sobol(v, static_cast<std::uint32_t>(i), scramble);
      }
      break;
    }
    case Pattern::Explicit: break;
  }
  return set;
}

PointSet ExplicitPoints(const std::vector<std::array<double, 4>>& u, int dimension) {
  PointSet set;
  set.dimension = dimension;
  set.u.reserve(u.size() * 4);
  for (const auto& p : u) set.u.insert(set.u.end(), p.begin(), p.end());
  return set;
}

}  // namespace warpreel
