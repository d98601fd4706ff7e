// Whole processes timed from the bench: wall time and peak memory of a child, and where the
// files of tests/bench are.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "bench/bench.h"

extern char** environ;

namespace warpreel::bench {

namespace {

/// The peak resident set of a live process (VmHWM), in MB; 0 once it is gone.
double PeakMb(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/status", pid));
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024;
  return 0;
}

/// The largest peak of pid and its descendants (matplotlib's ffmpeg is a child of python), as
/// /usr/bin/time reports the largest of a process and its children.
double TreePeakMb(pid_t pid) {
  double peak = PeakMb(pid);
  std::error_code ec;
  for (const auto& task :
       std::filesystem::directory_iterator(fmt::format("/proc/{}/task", pid), ec)) {
    std::ifstream children(task.path() / "children");
    for (pid_t child; children >> child;) peak = std::max(peak, TreePeakMb(child));
  }
  return peak;
}

}  // namespace

// wait4's ru_maxrss would report this process's own peak: posix_spawn's vfork child carries
// our address space's high-water mark into exec.
Timed RunTimed(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, 2, "/dev/null", O_WRONLY, 0);
  Timed t;
  auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &files, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (spawned != 0) return t;
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0) return t;
    t.peak_mb = std::max(t.peak_mb, TreePeakMb(pid));
    // VmHWM is a high-water mark, so sparse samples miss only what a process adds in its last
    // moments; sampling every 5 ms throughout cost a render at 1080p 3-20% of its wall time
    // (each wake-up of this thread pre-empts a render worker at nice 19), ffmpeg less
    const bool starting = SecondsSince(start) < 0.25;
    std::this_thread::sleep_for(std::chrono::milliseconds(starting ? 5 : 50));
  }
  t.seconds = SecondsSince(start);
  t.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return t;
}

Timed MedianRun(int runs, const std::vector<std::string>& argv) {
  return InterleavedMedians(runs, {argv}).front();
}

std::vector<Timed> InterleavedMedians(int runs,
                                      const std::vector<std::vector<std::string>>& commands) {
  std::vector<std::vector<Timed>> all(commands.size());
  std::vector<bool> failed(commands.size(), false);
  for (int round = 0; round < runs; ++round)
    for (std::size_t k = 0; k < commands.size(); ++k) {
      if (failed[k]) continue;
      all[k].push_back(RunTimed(commands[k]));
      failed[k] = !all[k].back().ok;
    }
  std::vector<Timed> medians;
  for (std::size_t k = 0; k < commands.size(); ++k) {
    if (failed[k]) {
      medians.push_back(all[k].back());
      continue;
    }
    std::sort(all[k].begin(), all[k].end(),
              [](const Timed& a, const Timed& b) { return a.seconds < b.seconds; });
    medians.push_back(all[k][all[k].size() / 2]);
  }
  return medians;
}

bool Succeeds(const std::vector<std::string>& argv) {
  return RunTimed(argv).ok;
}

std::string FindBenchFile(const std::string& name) {
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  for (std::filesystem::path dir :
       {std::filesystem::path("tests/bench"), exe.parent_path() / "../tests/bench",
        exe.parent_path() / "../../tests/bench"})
    if (std::filesystem::exists(dir / name, ec))
      return std::filesystem::canonical(dir / name, ec).string();
  return "";
}

std::string SelfPath() {
  std::error_code ec;
  return std::filesystem::read_symlink("/proc/self/exe", ec).string();
}

}  // namespace warpreel::bench
