#include "render/depth_order.h"
#include "math/per_thread.h"

#include <algorithm>
#include <array>
#include <utility>

namespace warpreel {

// A stable LSD radix sort of (high 32 bits of the key, id) entries, listed by ascending id, keeps
// equal highs in id order; the few runs of equal highs (depths within a millionth of each other)
// are then sorted by the whole key, then id. Eight-byte entries in three passes, where sixteen-byte
// (key, id) pairs took five or six: a third of the memory traffic.
void SortByDepth(const std::vector<std::uint64_t>& keys, std::vector<int>& ids) {
  struct Entry {
    std::uint32_t high;
    int id;
  };
  const int n = static_cast<int>(keys.size());
  std::vector<Entry>& entries = PerThread<std::vector<Entry>, struct EntryScratch>();
  std::vector<Entry>& scratch = PerThread<std::vector<Entry>, struct SortScratch>();
  entries.resize(n);
  scratch.resize(n);
  ids.resize(n);
  if (n == 0) return;
  for (int i = 0; i < n; ++i) entries[i] = {static_cast<std::uint32_t>(keys[i] >> 32), i};
  constexpr int kBits = 11, kPasses = (32 + kBits - 1) / kBits, kBins = 1 << kBits;
  constexpr std::uint32_t kMask = kBins - 1;
  std::array<std::array<std::uint32_t, kBins>, kPasses> count{};
  for (const Entry& e : entries)
    for (int pass = 0; pass < kPasses; ++pass) ++count[pass][(e.high >> (pass * kBits)) & kMask];
  for (int pass = 0; pass < kPasses; ++pass) {
    const int shift = pass * kBits;
    std::array<std::uint32_t, kBins>& bins = count[pass];
    // A digit every key shares leaves the order as it is (the top digits of nearby depths)
    if (bins[(entries[0].high >> shift) & kMask] == std::uint32_t(n)) continue;
    std::uint32_t start = 0;
    for (std::uint32_t& bin : bins) start += std::exchange(bin, start);
    for (const Entry& e : entries) scratch[bins[(e.high >> shift) & kMask]++] = e;
    entries.swap(scratch);
  }
  const auto before = [&](const Entry& a, const Entry& b) {
    return keys[a.id] != keys[b.id] ? keys[a.id] < keys[b.id] : a.id < b.id;
  };
  for (int begin = 0; begin < n;) {
    int end = begin + 1;
    while (end < n && entries[end].high == entries[begin].high) ++end;
    if (end - begin > 1) std::sort(entries.begin() + begin, entries.begin() + end, before);
    begin = end;
  }
  for (int i = 0; i < n; ++i) ids[i] = entries[i].id;
}

}  // namespace warpreel
