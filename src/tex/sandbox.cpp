#include "tex/sandbox.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "math/error.h"

namespace warpreel::tex {
namespace {

std::vector<char*> CStrings(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (const std::string& s : strings) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

}  // namespace

RunResult RunSandboxed(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                       const std::string& folder, const std::string& output, const Limits& limits) {
  // Everything the child needs is made before fork: after it, only async-signal-safe calls
  std::vector<char*> args = CStrings(argv), envp = CStrings(env);
  const std::string output_path = folder + "/" + output;
  const rlimit cpu{static_cast<rlim_t>(limits.cpu_seconds),
                   static_cast<rlim_t>(limits.cpu_seconds + 1)};
  const rlimit memory{static_cast<rlim_t>(limits.memory_bytes),
                      static_cast<rlim_t>(limits.memory_bytes)};
  const rlimit files{static_cast<rlim_t>(limits.file_bytes),
                     static_cast<rlim_t>(limits.file_bytes)};
  const rlimit no_core{0, 0};
  const pid_t pid = fork();
  if (pid < 0) throw UserError(fmt::format("cannot start {}: {}", argv[0], std::strerror(errno)));
  if (pid == 0) {
    setpgid(0, 0);
    const int in = open("/dev/null", O_RDONLY);
    const int out = open(output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (in < 0 || out < 0 || dup2(in, 0) < 0 || dup2(out, 1) < 0 || dup2(out, 2) < 0 ||
        chdir(folder.c_str()) != 0 || setrlimit(RLIMIT_CPU, &cpu) != 0 ||
        setrlimit(RLIMIT_AS, &memory) != 0 || setrlimit(RLIMIT_FSIZE, &files) != 0 ||
        setrlimit(RLIMIT_CORE, &no_core) != 0)
      _exit(126);
    for (int fd = 3; fd < 1024; ++fd) close(fd);  // none of warpreel's files reach the child
    execve(args[0], args.data(), envp.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so the group exists before any kill below
  RunResult result;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(limits.wall_seconds);
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR)
      throw UserError(fmt::format("waiting for {}: {}", argv[0], std::strerror(errno)));
    if (std::chrono::steady_clock::now() >= deadline) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      result.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // Whatever it started and left behind goes with it
  kill(-pid, SIGKILL);
  if (WIFEXITED(status))
    result.exited = true, result.status = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    result.status = WTERMSIG(status);
  if (result.exited && result.status == 127) throw UserError(fmt::format("cannot run {}", argv[0]));
  return result;
}

std::string FindProgram(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::string_view dirs(path);
  while (true) {
    const std::size_t colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    const std::string candidate =
        std::string(dir.empty() ? std::string_view(".") : dir) + "/" + name;
    struct stat st;
    if (stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        access(candidate.c_str(), X_OK) == 0)
      return candidate;
    if (colon == std::string_view::npos) return "";
    dirs.remove_prefix(colon + 1);
  }
}

TempFolder::TempFolder() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/warpreel-tex-XXXXXX";
  if (!mkdtemp(pattern.data()))
    throw UserError(
        fmt::format("cannot make a temporary folder {}: {}", pattern, std::strerror(errno)));
  path_ = pattern;
}

TempFolder::~TempFolder() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace warpreel::tex
