#pragma once
// The deterministic point sets whose uniforms the warps transport: grid, jittered, independent,
// halton, sobol and explicit. Every point keeps its id (its index) through every stage.
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace warpreel {

enum class Pattern { Grid, Jittered, Independent, Halton, Sobol, Explicit };

/// Names in scene-file spelling, in enum order.
inline constexpr std::array<std::string_view, 6> kPatternNames = {"grid",   "jittered", "independent",
                                                                  "halton", "sobol",    "explicit"};

/// N points of d <= 4 uniforms each, stored point-major: u[i * 4 + k] is u_{k+1} of point i.
struct PointSet {
  int dimension = 2;
  std::vector<double> u;
  int size() const { return static_cast<int>(u.size() / 4); }
  const double* point(int i) const { return &u[static_cast<std::size_t>(i) * 4]; }
};

/// Generates count points of the pattern (not Explicit) from seed. Grid and jittered stratify
/// (u1, u2) on a ceil(sqrt(count)) grid, and (u3, u4) on a second grid whose cells are a seeded
/// permutation of the first, so every pair of dimensions is stratified.
PointSet GeneratePoints(Pattern pattern, int count, int dimension, std::uint64_t seed);

/// The explicit uniforms given by a scene; missing dimensions are 0.5.
PointSet ExplicitPoints(const std::vector<std::array<double, 4>>& u, int dimension);

}  // namespace warpreel
