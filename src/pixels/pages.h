#pragma once
// Pages a buffer is about to be written all over, faulted in by one call instead of one trap per
// 4 KiB page: on this project's VM a page's first touch cost ~12 us by trap (3.1 ms per MB) and
// half that by MADV_POPULATE_WRITE (1.6 ms per MB), and a render's surfaces and frame buffers
// are ~40 MB of first touches. Header-only, shared by render and encode.
#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace warpreel {

/// Faults in, writable, the whole pages inside [data, data + bytes) (Linux 5.14 and later;
/// elsewhere, or where the kernel refuses, the first writes fault them in as before). Returns
/// whether the kernel did.
inline bool PopulatePages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + page - 1) / page * page;
  const std::uintptr_t last = (begin + bytes) / page * page;
  return first < last &&
         madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_WRITE) == 0;
#else
  (void)data, (void)bytes;
  return false;
#endif
}

}  // namespace warpreel
