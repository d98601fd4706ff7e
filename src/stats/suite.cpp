#include "stats/suite.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <set>
#include <string>
#include <thread>

namespace warpreel {
namespace {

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
  for (const Warp* warp : warps) cases.push_back({warp, warp->defaults()});
  for (const Warp* warp : warps) {
    std::set<std::string> seen{DescribeParams(*warp, warp->defaults())};
    for (const WarpParams& params : warp->check_variants())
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
