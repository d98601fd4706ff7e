#pragma once
// How warpreel's process takes memory from the kernel: transparent huge pages off, freed blocks
// kept for the next frame, and the encoder's heap faulted in ahead of x264's frames.
#include <cstddef>
#include <cstdint>

namespace warpreel {

/// Turns transparent huge pages off for this process and the processes it starts (Linux's
/// PR_SET_THP_DISABLE, inherited across fork and exec), so that x264's frames and our surfaces
/// are backed by 4 KiB pages. Returns false where the kernel refuses (a hint only).
bool TurnOffHugePages();

/// Keeps the memory glibc's malloc frees for the next allocation instead of handing it back to
/// the kernel (M_MMAP_THRESHOLD and M_TRIM_THRESHOLD), so that a frame's buffers taken again every
/// frame are not fresh pages every frame. Returns false where the allocator is not glibc's.
bool KeepFreedMemory();

/// Keeps the next bytes of the calling thread's heap faulted in ahead of its allocations. x264
/// takes its frames (~7 MB each at 1080p, ~200 MB in all at preset veryfast) from the heap of the
/// thread that feeds it, over a render's first frames, and each of their pages faulted in by its
/// first write on x264's threads, one trap a page; keep() before each frame is handed over takes
/// the next bytes of that heap and faults them in at once (MADV_POPULATE_WRITE), and gives them
/// back, so x264's next frames are pages already there. Does nothing unless KeepFreedMemory()
/// succeeded (a heap that hands freed blocks back would map, fault in and unmap them each time).
class PagesAhead {
 public:
  explicit PagesAhead(std::size_t bytes);
  void keep();

 private:
  std::size_t bytes_;
  std::uintptr_t populated_end_ = 0;  ///< faulted in below this address, as far as keep() knows
};

/// What /proc/self/status says of this process's transparent huge pages (its THP_enabled line,
/// Linux 5.0 and later): 1 on, 0 off, -1 where the kernel does not say.
int HugePagesEnabled();

}  // namespace warpreel
