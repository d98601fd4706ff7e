#include "stats/suite.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <set>
#include <string>
#include <thread>

namespace warpreel {
namespace {

/// A direction at polar angle theta and azimuth phi, in degrees.
Vec3 Direction(double theta_degrees, double phi_degrees) {
  double theta = theta_degrees * Pi<double> / 180, phi = phi_degrees * Pi<double> / 180;
  return SphericalDirection(std::sin(theta), std::cos(theta), phi);
}

WarpParams Ggx(double alpha_x, double alpha_y) {
  WarpParams p;
  p.alpha_x = alpha_x;
  p.alpha_y = alpha_y;
  return p;
}

WarpParams GgxView(double alpha_x, double alpha_y, double theta, double phi) {
  WarpParams p = Ggx(alpha_x, alpha_y);
  p.wi = Direction(theta, phi);
  return p;
}

/// The settings beyond the defaults each family is tested at.
std::vector<WarpParams> Variants(std::string_view name) {
  std::vector<WarpParams> out;
  auto add = [&](auto set) {
    WarpParams p;
    set(p);
    out.push_back(p);
  };
  const std::vector<std::pair<double, double>> alphas = {
      {0.05, 0.05}, {0.5, 0.5}, {1, 1}, {0.05, 0.6}, {0.8, 0.1}};
  if (name == "exponential" || name == "rayleigh") {
    for (double rate : {0.5, 2.0}) add([&](WarpParams& p) { p.rate = rate; });
  } else if (name.starts_with("triangle_")) {
    // Skinny (aspect about 25:1) and tilted out of the xy plane
    add([](WarpParams& p) {
      p.p = {0, 0, 0};
      p.q = {2, 0.1, 0.3};
      p.r = {1.2, 0.1, 0.25};
    });
  } else if (name == "ggx_ndf") {
    for (auto [ax, ay] : alphas) out.push_back(Ggx(ax, ay));
  } else if (name == "ggx_vndf") {
    for (auto [ax, ay] : alphas) out.push_back(Ggx(ax, ay));
    out.push_back(GgxView(0.3, 0.3, 2, 0));     // near the normal
    out.push_back(GgxView(0.3, 0.3, 80, 0));    // grazing
    out.push_back(GgxView(0.05, 0.6, 80, 45));  // grazing, anisotropic, off the axes
    out.push_back(GgxView(0.8, 0.1, 60, 120));
  } else if (name == "henyey_greenstein") {
    for (double g : {-0.9, 0.0, 0.3, 0.9}) add([&](WarpParams& p) { p.g = g; });
  } else if (name == "von_mises_fisher") {
    for (double kappa : {0.0, 1.0, 10.0, 100.0}) add([&](WarpParams& p) { p.kappa = kappa; });
  }
  return out;
}

/// FNV-1a: a hash that is the same on every platform, unlike std::hash.
std::uint64_t Fnv1a(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

/// SplitMix64's finaliser (Steele et al. 2014): nearby inputs give unrelated seeds.
std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<CheckCase> CheckCases(std::span<const Warp* const> warps) {
  std::vector<CheckCase> cases;
  for (const Warp* warp : warps) cases.push_back({warp, WarpParams{}});
  for (const Warp* warp : warps) {
    std::set<std::string> seen{DescribeParams(*warp, WarpParams{})};
    for (const WarpParams& params : Variants(warp->name()))
      if (seen.insert(DescribeParams(*warp, params)).second) cases.push_back({warp, params});
  }
  return cases;
}

std::uint64_t CaseSeed(std::uint64_t seed, const CheckCase& test) {
  std::string label =
      std::string(test.warp->name()) + " " + DescribeParams(*test.warp, test.params);
  return Mix(Mix(seed) ^ Fnv1a(label));
}

std::vector<ChiSquareResult> RunChiSquareTests(std::span<const CheckCase> cases,
                                               ChiSquareOptions options, double alpha,
                                               int threads) {
  options.significance = SidakSignificance(alpha, static_cast<int>(cases.size()));
  std::vector<ChiSquareResult> results(cases.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < cases.size();) {
      ChiSquareOptions own = options;
      own.seed = CaseSeed(options.seed, cases[i]);
      try {
        results[i] = ChiSquareTest(*cases[i].warp, cases[i].params, own);
      } catch (const std::exception& e) {
        // A throwing warp is a failed test, not a crashed run
        results[i].warp = std::string(cases[i].warp->name());
        results[i].params = DescribeParams(*cases[i].warp, cases[i].params);
        results[i].samples = own.samples;
        results[i].significance = own.significance;
        results[i].reason = std::string("exception: ") + e.what();
      }
    }
  };
  int count = std::clamp(threads, 1, static_cast<int>(std::max<size_t>(cases.size(), 1)));
  {
    std::vector<std::jthread> pool;  // joined at the end of this block, before results are read
    for (int t = 1; t < count; ++t) pool.emplace_back(work);
    work();
  }
  return results;
}

}  // namespace warpreel
