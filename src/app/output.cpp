#include "app/output.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <unistd.h>

#include "math/error.h"

namespace warpreel {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void OnSignal(int) { g_interrupted.store(true); }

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

}  // namespace

TempOutput::TempOutput(std::string path) : path_(std::move(path)) {
  CheckFolder(path_);
  temp_ = TempNameFor(path_);
}

TempOutput::~TempOutput() {
  if (!committed_) std::remove(temp_.c_str());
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
}

bool Interrupted() { return g_interrupted.load(); }

void ThrowIfInterrupted() {
  if (Interrupted()) throw UserError("interrupted; no output was written");
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  TempOutput out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) throw UserError(fmt::format("{}: write failed (is the disk full?)", path));
  }
  out.Commit();
}

}  // namespace warpreel
