#include "app/memory.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <malloc.h>
#include <sys/prctl.h>

#include "pixels/pages.h"

namespace warpreel {

// Why off. On a VM whose host takes back the guest's free memory (virtio free page reporting,
// as under Firecracker: blocks of 2 MB and more, which is what a huge page needs), a huge page's
// first touch makes the host back 2 MB again: 3-11 ms per MB here, against 0.35-0.5 ms per MB
// for 4 KiB pages, which come from the small free blocks the host never takes. x264 asks for huge
// pages for its frames (MADV_HUGEPAGE), so a 1080p render at preset medium (~530 MB) spent 3-4.5 s
// of system time in clear_page whenever it ran after a pause: 6.7-7.9 s against 4.0-4.4 s with
// huge pages off (same bytes out). Where huge pages come back at once (a render right after
// another) they gain nothing measurable: 4.14 s against 4.20 s (medians of 4, within the noise).
bool TurnOffHugePages() {
#ifdef PR_SET_THP_DISABLE
  return prctl(PR_SET_THP_DISABLE, 1, 0, 0, 0) == 0;
#else
  return false;
#endif
}

// Why kept. glibc hands a freed block of more than 128 KB back to the kernel (munmap, or a trim
// of the heap's top), and the next frame's block of the same size is fresh pages again, each
// first touch a page fault: ~11 us a 4 KiB page on this VM. A frame's draw list and buffers are
// freed and taken again every frame, so triangle (its grid's polylines) paid ~170 faults a frame,
// a fifth of its frame's cost in the kernel (91k faults in 120 frames against ~70k for the other
// scenes, most of those at start-up). Any setting turns glibc's sliding mmap threshold off, so
// both are set: blocks up to the largest threshold glibc allows come from the heap, and a heap
// keeps what is freed at its top.
namespace {
std::atomic<bool> freed_memory_kept{false};
// Blocks up to this size come from the heap (glibc's largest mmap threshold on 64-bit machines)
constexpr std::size_t kMmapThreshold = std::size_t(32) << 20;
}  // namespace

bool KeepFreedMemory() {
#if defined(__GLIBC__)
  constexpr int kTrimThreshold = 1 << 30;
  // (the sanitizers' allocators answer mallopt with 0: they keep their own ways)
  const bool kept = mallopt(M_MMAP_THRESHOLD, int(kMmapThreshold)) == 1 &&
                    mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  freed_memory_kept = kept;
  return kept;
#else
  return false;
#endif
}

PagesAhead::PagesAhead(std::size_t bytes) : bytes_(bytes) {}

void PagesAhead::keep() {
  if (!freed_memory_kept || bytes_ == 0) return;
  // In blocks below the mmap threshold, so that they come from the heap: its next free bytes,
  // where the next frames will be taken from
  constexpr std::size_t kBlock = kMmapThreshold / 2;
  std::vector<std::uint8_t*> blocks;
  for (std::size_t taken = 0; taken < bytes_; taken += kBlock) {
    const std::size_t n = std::min(kBlock, bytes_ - taken);
    auto* p = static_cast<std::uint8_t*>(std::malloc(n));
    if (!p) break;
    blocks.push_back(p);
    // Faulted in once only: again, the kernel would walk the pages present (~0.15 us each)
    const auto begin = reinterpret_cast<std::uintptr_t>(p), end = begin + n;
    if (end > populated_end_) {
      const std::uintptr_t from = std::max(begin, populated_end_);
      (void)PopulatePages(reinterpret_cast<void*>(from), end - from);
      populated_end_ = end;
    }
  }
  for (std::uint8_t* p : blocks) std::free(p);
}

int HugePagesEnabled() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("THP_enabled:", 0) == 0) return std::stoi(line.substr(12));
  return -1;
}

}  // namespace warpreel
