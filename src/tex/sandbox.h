#pragma once
// Running a program on someone else's input: in a folder of its own, stdin from /dev/null, its
// output to a file there, under CPU, memory and file-size limits and a wall clock, in a process
// group of its own that is killed whole when the clock runs out.
#include <string>
#include <vector>

namespace warpreel::tex {

struct Limits {
  double wall_seconds = 8;
  int cpu_seconds = 5;
  long long memory_bytes = 1LL << 30;  ///< address space
  long long file_bytes = 64LL << 20;   ///< the largest file it may write
};

struct RunResult {
  bool timed_out = false;
  bool exited = false;  ///< false when a signal ended it (its CPU or file-size limit included)
  int status = 0;       ///< the exit status, or the signal's number
  bool ok() const { return exited && status == 0 && !timed_out; }
};

/// Runs argv (argv[0] a path) in folder with exactly the environment env ("NAME=value"), its
/// stdout and stderr to folder/output. Throws UserError when it cannot be started.
RunResult RunSandboxed(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                       const std::string& folder, const std::string& output, const Limits& limits);

/// The program's path through PATH as execvp would find it, or "" when there is none.
std::string FindProgram(const std::string& name);

/// A fresh folder of the user's own (mkdtemp under TMPDIR or /tmp), removed with what it holds
/// when this is destroyed.
class TempFolder {
 public:
  TempFolder();
  ~TempFolder();
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace warpreel::tex
