#pragma once
// The chi-square tests `warpreel check` and ctest run: every warp at its default parameters, and
// the parameterised ones at the values that stress them (tiny and anisotropic roughness, grazing
// views, strong forward and back scattering, concentrated lobes, skinny triangles).
#include <span>
#include <vector>

#include "stats/chi2.h"
#include "warps/warp.h"

namespace warpreel {

/// One test: a warp at one parameter setting.
struct CheckCase {
  const Warp* warp = nullptr;
  WarpParams params;
};

/// The tests for these warps, in their order: defaults first, then each warp's variants.
/// Variants of warps that are not given are skipped; equal settings are run once.
std::vector<CheckCase> CheckCases(std::span<const Warp* const> warps);

/// The seed of a test's samples: `seed` mixed with the warp and its parameters, so that a test
/// draws the same samples whether it runs alone or among others.
std::uint64_t CaseSeed(std::uint64_t seed, const CheckCase& test);

/// Runs the tests on up to `threads` threads, each at the Sidak level that keeps the family-wise
/// level alpha; results come in the order of the cases whatever the threads do.
std::vector<ChiSquareResult> RunChiSquareTests(std::span<const CheckCase> cases,
                                               ChiSquareOptions options, double alpha, int threads);

}  // namespace warpreel
