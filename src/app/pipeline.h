#pragma once
// The render pipeline: frames composed and rasterised on worker threads (one surface each),
// converted for the encoder there, and handed to it in order through a bounded window, so both
// cores stay busy and memory stays flat whatever the length of the scene.
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "encode/encoder.h"
#include "render/labels.h"
#include "scene/scene.h"

namespace warpreel {

/// Threads started before the video module loads, which RunRender runs its workers and the
/// encoder's opening on. While dlopen loads libav's 130-odd libraries (55-90 ms), glibc's
/// pthread_create waits for it (a new thread's TLS is set up under the loader's lock): the
/// render's threads, made once the scene was read, started only when the module was in.
class ThreadReserve {
 public:
  explicit ThreadReserve(int count);
  ~ThreadReserve();  ///< waits for the tasks given to finish; the others' threads end unused
  ThreadReserve(const ThreadReserve&) = delete;
  ThreadReserve& operator=(const ThreadReserve&) = delete;

  /// A task running on a thread of its own; join() (or the destructor) waits for it.
  class Task {
   public:
    Task() = default;
    Task(Task&&) noexcept = default;
    Task& operator=(Task&&) noexcept;
    ~Task() { join(); }
    void join();

   private:
    friend class ThreadReserve;
    struct Slot;
    std::shared_ptr<Slot> slot_;  // a reserved thread's
    std::thread thread_;          // or a thread made for the task
  };
  /// Runs task on a reserved thread, or on a new one once they are all taken. The task must not
  /// throw (the render's catch their exceptions themselves).
  Task run(std::function<void()> task);

 private:
  std::mutex mutex_;
  std::vector<std::shared_ptr<Task::Slot>> idle_;
};

struct RenderJob {
  const Scene* scene = nullptr;
  std::shared_ptr<const LabelBook> labels;  ///< the scene's typeset labels (none: as written)
  int width = 1920, height = 1080, fps = 60;
  int first = 0, last = 0;  ///< frames [first, last)
  int threads = 2;
  std::optional<VideoFormat> format;  ///< no video when unset (frames only)
  std::string video_path;             ///< where the encoder writes (a temporary name)
  EncodeSettings encode;
  std::string png_dir, svg_dir;  ///< per-frame outputs, empty for none
  bool progress = false;         ///< draw a progress bar on stderr
  ThreadReserve* reserve = nullptr;  ///< threads made ahead of the render's (none: made then)
};

struct RenderStats {
  int frames = 0;
  double seconds = 0;  ///< wall time
};

RenderStats RunRender(const RenderJob& job);

}  // namespace warpreel
