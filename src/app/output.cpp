#include "app/output.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "math/error.h"

namespace warpreel {
namespace {

std::atomic<bool> g_interrupted{false};

// The temporaries alive now, so that a second Ctrl-C, which ends the process at once instead of
// waiting for the frames in flight, still removes them. Plain pointers: the handler may only
// read atomics and call unlink.
constexpr int kMaxTemps = 256;
std::atomic<const char*> g_temps[kMaxTemps];

void Register(const char* temp) {
  for (auto& slot : g_temps) {
    const char* empty = nullptr;
    if (slot.compare_exchange_strong(empty, temp)) return;
  }
}

void Unregister(const char* temp) {
  for (auto& slot : g_temps) {
    const char* mine = temp;
    if (slot.compare_exchange_strong(mine, nullptr)) return;
  }
}

extern "C" void OnSignal(int) {
  if (!g_interrupted.exchange(true)) return;
  for (auto& slot : g_temps)
    if (const char* temp = slot.load()) ::unlink(temp);
  ::_exit(1);
}

// Refused up front rather than after minutes of rendering: a video needs more than this.
constexpr unsigned long long kMinFreeBytes = 64 << 10;

std::string TempNameFor(const std::filesystem::path& path) {
  static std::atomic<int> counter{0};
  std::filesystem::path dir = path.parent_path();
  std::string name = fmt::format(".{}.tmp-{}-{}", path.filename().string(), ::getpid(), counter++);
  return (dir / name).string();
}

void CheckFolder(const std::filesystem::path& path) {
  std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw UserError(fmt::format("{}: the folder {} does not exist", path.string(), dir.string()));
  if (::access(dir.c_str(), W_OK) != 0)
    throw UserError(fmt::format("{}: cannot write into the folder {}", path.string(), dir.string()));
  if (std::filesystem::is_directory(path, ec))
    throw UserError(fmt::format("{}: is a folder; give a file name such as {}/out.mp4", path.string(), path.string()));
}

void CheckFreeSpace(const std::filesystem::path& path) {
  std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  struct statvfs disk {};
  if (::statvfs(dir.c_str(), &disk) != 0) return;
  unsigned long long free = static_cast<unsigned long long>(disk.f_bavail) * disk.f_frsize;
  if (free < kMinFreeBytes)
    throw UserError(fmt::format("{}: the disk of {} is full ({} kB free)", path.string(), dir.string(), free >> 10));
}

}  // namespace

TempOutput::TempOutput(std::string path) : path_(std::move(path)) {
  CheckFolder(path_);
  // Creating the temporary now finds what access() cannot see (a read-only disk, and folders
  // root may not write either) before any frame is rendered; a stale one of a dead run with
  // our pid is skipped, never overwritten
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    temp_ = TempNameFor(path_);
    fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0)
    throw UserError(fmt::format("{}: cannot write into the folder {}: {}", path_,
                                std::filesystem::path(temp_).parent_path().string(), std::strerror(errno)));
  ::close(fd);
  Register(temp_.c_str());
  try {
    CheckFreeSpace(path_);
  } catch (...) {
    std::remove(temp_.c_str());
    Unregister(temp_.c_str());
    throw;
  }
}

TempOutput::~TempOutput() {
  if (!committed_) std::remove(temp_.c_str());
  Unregister(temp_.c_str());
}

void TempOutput::Commit() {
  std::error_code ec;
  std::filesystem::rename(temp_, path_, ec);
  if (ec) throw UserError(fmt::format("{}: cannot move the finished file into place: {}", path_, ec.message()));
  committed_ = true;
}

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // A closed pipe (-o - | head) is a write error with a message and exit 1, not a silent death
  std::signal(SIGPIPE, SIG_IGN);
}

bool Interrupted() { return g_interrupted.load(); }

void ThrowIfInterrupted() {
  if (Interrupted()) throw UserError("interrupted; no output was written");
}

void TempOutput::Write(const std::string& bytes) const {
  std::ofstream f(temp_, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) throw UserError(fmt::format("{}: write failed (is the disk full?)", path_));
}

void RemoveStaleTemporaries(const std::string& output) {
  std::filesystem::path path(output);
  std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  std::string prefix = fmt::format(".{}.tmp-", path.filename().string());
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    std::error_code ignored;
    if (pid > 0 && pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      std::filesystem::remove(it->path(), ignored);
  }
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  TempOutput out(path);
  out.Write(bytes);
  out.Commit();
}

}  // namespace warpreel
