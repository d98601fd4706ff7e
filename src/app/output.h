#pragma once
// Outputs are atomic: written under a temporary name in the target folder and renamed into place
// only when complete. An error, SIGINT or SIGTERM removes the temporary and leaves any existing
// file of the real name untouched.
#include <string>

namespace warpreel {

class TempOutput {
 public:
  /// Checks the folder of path is writable (creating nothing else) and picks a temporary name.
  explicit TempOutput(std::string path);
  ~TempOutput();
  TempOutput(const TempOutput&) = delete;
  TempOutput& operator=(const TempOutput&) = delete;
  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  /// Writes bytes to the temporary; a failure names the real path.
  void Write(const std::string& bytes) const;
  /// Renames the temporary into place.
  void Commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

/// Installs SIGINT/SIGTERM handlers that only raise a flag; long loops poll it.
void InstallInterruptHandlers();
/// True once SIGINT or SIGTERM arrived.
bool Interrupted();
/// Throws UserError("interrupted") when a signal arrived.
void ThrowIfInterrupted();

/// Removes the temporaries of output left by runs that were killed outright (SIGKILL, the OOM
/// killer, a power cut): those whose pid is no longer a live process.
void RemoveStaleTemporaries(const std::string& output);

/// Writes bytes to path atomically (temporary + rename).
void WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace warpreel
