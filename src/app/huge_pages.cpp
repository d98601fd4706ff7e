#include "app/huge_pages.h"

#include <fstream>
#include <string>

#include <sys/prctl.h>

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

int HugePagesEnabled() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("THP_enabled:", 0) == 0) return std::stoi(line.substr(12));
  return -1;
}

}  // namespace warpreel
