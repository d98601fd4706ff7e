#pragma once
// Transparent huge pages, which warpreel turns off for its whole process.

namespace warpreel {

/// Turns transparent huge pages off for this process and the processes it starts (Linux's
/// PR_SET_THP_DISABLE, inherited across fork and exec), so that x264's frames and our surfaces
/// are backed by 4 KiB pages. Returns false where the kernel refuses (a hint only).
bool TurnOffHugePages();

/// What /proc/self/status says of this process's transparent huge pages (its THP_enabled line,
/// Linux 5.0 and later): 1 on, 0 off, -1 where the kernel does not say.
int HugePagesEnabled();

}  // namespace warpreel
