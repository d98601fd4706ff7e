#include "app/pipeline.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <deque>
#include <exception>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include <fmt/format.h>

#include "app/memory.h"
#include "app/output.h"
#include "app/progress.h"
#include "render/compose.h"
#include "render/dot_sprites.h"
#include "render/raster.h"
#include "render/svg.h"

namespace warpreel {
namespace {

// Drawn frames that may be finished ahead of the one the encoder waits for, per worker (a 1080p
// frame in the window is 3 MB of YUV). Repeats of a held frame cost nothing to keep and do not
// count, so the workers draw a hold's next move while x264 encodes the hold, which it does on
// less than two cores (triangle_formulas, 0-239 at ultrafast: 1.13 -> 1.11 of the floor's wall
// time; the window in all frames, 3 interleaved rounds); up to this many windows of frames ahead.
constexpr int kWindowPerThread = 3;
constexpr int kMaxAheadPerWindow = 64;

/// A frame ready for the encoder: converted, or the previous frame again.
struct Finished {
  PreparedFrame frame;
  bool repeat = false;
};

// How long the encoder thread waits for a worker's frame before drawing it itself: a few times
// what a frame costs in CPU, so only a worker that is not getting the CPU loses its frame. For
// the render's first frame, the longest: it also loads fonts and builds sprites, and drawing it on
// the encoder thread as well cost a third surface (+10 MB at 1080p, a peak of 159 MB instead of
// 149 MB in some renders) while the encoder had nothing else to do.
std::chrono::nanoseconds Patience(std::int64_t frame_cpu_ns, bool first_frame) {
  constexpr std::int64_t kLongest = 200'000'000;
  return std::chrono::nanoseconds(
      first_frame ? kLongest : std::clamp<std::int64_t>(8 * frame_cpu_ns, 10'000'000, kLongest));
}

/// CPU time the calling thread has used, ns.
std::int64_t ThreadCpuNs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return std::int64_t(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

std::string FramePath(const std::string& dir, int frame, const char* ext) {
  return (std::filesystem::path(dir) / fmt::format("frame_{:05d}.{}", frame, ext)).string();
}

/// Lowers the calling thread's priority to the lowest (Linux: the nice value is per thread).
void YieldToEncoder() {
  // A hint only: a thread that cannot lower its priority still renders
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 19);
}

/// How far ahead of x264 the encoder thread's heap is faulted in (see PagesAhead): two frames'
/// ARGB32 bytes, about what x264 takes for one frame of its lookahead. Only where x264 keeps a
/// lookahead: ggx at 10k points, 1080p, frames 120-359 took 66k page faults at preset veryfast
/// and 23k so, 0.3-0.45 s less CPU (3 interleaved pairs), 1.137 -> 1.08 times the floor's wall
/// time, for 30 MB more at its peak (336 -> 368 MB; pages x264 takes and never writes); at
/// medium 8.12 -> 7.71 s for 512 -> 600 MB. Without a lookahead (ultrafast) x264 keeps a handful
/// of frames: 25k -> 17k faults for 1% of the time and 27 MB more (153 -> 180 MB), over the
/// 150 MB that preset's renders keep to.
std::size_t PagesAheadFor(const RenderJob& job) {
  if (job.format != VideoFormat::Mp4 || !X264KeepsLookahead(job.encode)) return 0;
  return std::size_t(8) * job.width * job.height;
}

}  // namespace

struct ThreadReserve::Task::Slot {
  std::mutex mutex;
  std::condition_variable given;
  std::function<void()> task;  ///< set once, under mutex
  bool quit = false;           ///< the reserve ends without a task for this thread
  std::thread thread;
};

ThreadReserve::ThreadReserve(int count) {
  for (int i = 0; i < count; ++i) {
    auto slot = std::make_shared<Task::Slot>();
    slot->thread = std::thread([s = slot.get()] {
      std::function<void()> task;
      {
        std::unique_lock lock(s->mutex);
        s->given.wait(lock, [&] { return s->task || s->quit; });
        if (!s->task) return;
        task = std::move(s->task);
      }
      task();
    });
    idle_.push_back(std::move(slot));
  }
}

ThreadReserve::~ThreadReserve() {
  for (const std::shared_ptr<Task::Slot>& slot : idle_) {
    {
      std::lock_guard lock(slot->mutex);
      slot->quit = true;
    }
    slot->given.notify_one();
    slot->thread.join();
  }
}

ThreadReserve::Task ThreadReserve::run(std::function<void()> task) {
  Task started;
  std::shared_ptr<Task::Slot> slot;
  {
    std::lock_guard lock(mutex_);
    if (!idle_.empty()) {
      slot = std::move(idle_.back());
      idle_.pop_back();
    }
  }
  if (!slot) {
    started.thread_ = std::thread(std::move(task));
    return started;
  }
  {
    std::lock_guard lock(slot->mutex);
    slot->task = std::move(task);
  }
  slot->given.notify_one();
  started.slot_ = std::move(slot);
  return started;
}

ThreadReserve::Task& ThreadReserve::Task::operator=(Task&& other) noexcept {
  join();
  slot_ = std::move(other.slot_);
  thread_ = std::move(other.thread_);
  return *this;
}

void ThreadReserve::Task::join() {
  if (slot_) {
    slot_->thread.join();  // it ends with its task
    slot_.reset();
  }
  if (thread_.joinable()) thread_.join();
}

RenderStats RunRender(const RenderJob& job) {
  auto start = std::chrono::steady_clock::now();
  StageCache cache(*job.scene);
  cache.set_labels(job.labels);
  Composer composer(cache, job.width, job.height);
  // Opening x264 takes 15-35 ms, and a worker's first frame (fonts, dot sprites) as long: the
  // encoder opens on a thread of its own while the workers draw, and they take their converters
  // once it is open.
  ThreadReserve none(0);
  ThreadReserve& reserve = job.reserve ? *job.reserve : none;
  std::packaged_task<std::unique_ptr<VideoEncoder>()> open;
  std::future<std::unique_ptr<VideoEncoder>> opening;
  ThreadReserve::Task opener;  // (joined before open is destroyed)
  if (job.format) {
    EncodeSettings settings = job.encode;
    settings.width = job.width, settings.height = job.height, settings.fps = job.fps;
    open = std::packaged_task<std::unique_ptr<VideoEncoder>()>(
        [&job, settings] { return VideoEncoder::Open(job.video_path, *job.format, settings); });
    opening = open.get_future();
    opener = reserve.run([&open] { open(); });
  }
  std::promise<VideoEncoder*> opened;
  const std::shared_future<VideoEncoder*> encoder_ready = opened.get_future().share();
  std::unique_ptr<VideoEncoder> encoder;
  int passes = 1;  // the encoder's, once it is open
  int total = job.last - job.first;
  int threads = std::max(1, std::min(job.threads, total));
  std::optional<Progress> progress;

  // One renderer per thread: its own surface and converter; the dots' sprites shared.
  const auto sprites = std::make_shared<SharedDotSprites>();
  struct Renderer {
    explicit Renderer(std::shared_ptr<SharedDotSprites> sprites) : rasterizer(std::move(sprites)) {}
    Rasterizer rasterizer;
    std::unique_ptr<FrameConverter> converter;
  };

  const auto time = [&](int frame) { return static_cast<double>(frame) / job.fps; };
  const bool files_wanted = !job.svg_dir.empty() || !job.png_dir.empty();
  // A held picture is drawn once: a frame whose panels' times are the previous frame's is that
  // frame again, and the encoder gets the previous one once more (unless every frame writes files
  // of its own). Known for every frame before drawing starts: a few microseconds a frame.
  std::vector<bool> repeats(static_cast<std::size_t>(total), false);
  if (job.format && !files_wanted && total > 0) {
    std::vector<PanelTime> previous = composer.times(time(job.first));
    for (int f = job.first + 1; f < job.last; ++f) {
      std::vector<PanelTime> now = composer.times(time(f));
      repeats[f - job.first] = now == previous;
      previous = std::move(now);
    }
  }
  const auto repeats_previous = [&](int f) { return f < job.last && repeats[f - job.first]; };
  // drawn_before[i]: how many of the first i frames are drawn (not repeats)
  std::vector<int> drawn_before(static_cast<std::size_t>(total) + 1, 0);
  for (int i = 0; i < total; ++i) drawn_before[i + 1] = drawn_before[i] + (repeats[i] ? 0 : 1);
  const auto drawn_between = [&](int a, int b) {  // in frames [a, b)
    return drawn_before[b - job.first] - drawn_before[a - job.first];
  };

  for (int pass = 0; pass < passes; ++pass) {
    std::mutex mutex;
    std::condition_variable ready, room;
    std::map<int, Finished> done;  // finished frames waiting for their turn
    int next_claim = job.first, next_write = job.first;
    std::exception_ptr failure;
    bool stop = false;
    int window = kWindowPerThread * threads;
    int held = 0;  // 1 while the encoder thread keeps a frame to repeat: it takes a window place
    std::int64_t frame_cpu_ns = 0;  // a worker's CPU time per frame, a running mean (under mutex)

    // Frames below this one are written or being drawn by the encoder thread: a worker still on
    // one gives it up between steps, unless it writes the frame's files
    std::atomic<int> wanted_from{job.first};

    // Draws frame f. Its claimer (a worker, or the encoder thread taking a frame no worker has)
    // writes its per-frame files; the encoder thread drawing a claimed frame too does not. A
    // claimer without files to write returns nothing for a frame the encoder thread took over.
    auto render = [&](Renderer& r, int f, bool claimer) -> std::optional<Finished> {
      if (repeats_previous(f)) return Finished{{}, true};
      DrawList list = composer.frame(time(f));
      Finished prepared;
      const bool files = claimer && pass == 0 && files_wanted;
      const auto given_up = [&] {
        return claimer && !files && f < wanted_from.load(std::memory_order_relaxed);
      };
      if (given_up()) return std::nullopt;
      if (files && !job.svg_dir.empty())
        WriteFileAtomically(FramePath(job.svg_dir, f, "svg"), ToSvg(list));
      if (job.format || (files && !job.png_dir.empty())) {
        const Image& image = r.rasterizer.draw(list);
        if (given_up()) return std::nullopt;
        if (files && !job.png_dir.empty()) {
          TempOutput png(FramePath(job.png_dir, f, "png"));
          WritePng(image, png.temp_path());
          png.Commit();
        }
        if (job.format) {
          if (!r.converter) r.converter = encoder_ready.get()->make_converter(pass);
          prepared.frame = r.converter->convert(
              {image.pixels.data(), image.stride, image.width, image.height, &image.damage});
        }
      }
      return prepared;
    };

    // Workers draw ahead at the lowest priority, so on a machine with as many cores as x264 has
    // threads they run in the time x264 leaves idle instead of taking it from the encoder.
    auto worker = [&] {
      try {
        YieldToEncoder();
        Renderer renderer(sprites);
        // The surface first: its pages are touched while the video module may still be loading,
        // which would hold the frame's first thread_local (see PreloadEncodeModule)
        if (job.format || !job.png_dir.empty()) renderer.rasterizer.prepare(job.width, job.height);
        for (;;) {
          int f;
          {
            std::unique_lock lock(mutex);
            room.wait(lock, [&] {
              return stop || next_claim >= job.last ||
                     (next_claim < next_write + kMaxAheadPerWindow * window &&
                      drawn_between(next_write, next_claim + 1) <= window - held);
            });
            if (stop || next_claim >= job.last) return;
            f = next_claim++;
          }
          const std::int64_t cpu_before = ThreadCpuNs();
          std::optional<Finished> prepared = render(renderer, f, /*claimer=*/true);
          if (!prepared) continue;  // the encoder thread drew it
          const std::int64_t cpu = ThreadCpuNs() - cpu_before;
          std::lock_guard lock(mutex);
          // (a repeat costs nothing, and would make the patience too short for a drawn frame)
          if (!prepared->repeat)
            frame_cpu_ns = frame_cpu_ns ? frame_cpu_ns + (cpu - frame_cpu_ns) / 4 : cpu;
          // The encoder thread may have drawn this frame itself meanwhile
          if (f >= next_write) done.emplace(f, std::move(*prepared));
          ready.notify_all();
        }
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
        ready.notify_all();
        room.notify_all();
      }
    };

    std::vector<ThreadReserve::Task> pool;
    for (int i = 0; i < threads; ++i) pool.push_back(reserve.run(worker));
    try {
      if (opening.valid()) {
        try {
          encoder = opening.get();
        } catch (...) {
          opened.set_exception(std::current_exception());  // wakes workers waiting for it
          throw;
        }
        opened.set_value(encoder.get());
        passes = encoder->passes();
      }
      if (!progress) progress.emplace(job.progress, total * passes);
      // The encoder thread's own renderer: when the frame it needs is not ready (no worker has
      // started it, or a starved worker has not finished it within the patience), it draws that
      // frame at its own priority, so a busy machine slows the workers but never stalls the render.
      std::optional<Renderer> own;
      PreparedFrame last;  // the frame written last, for a repeat of it
      PagesAhead ahead(PagesAheadFor(job));
      auto waiting_since = std::chrono::steady_clock::now();
      while (next_write < job.last) {
        Finished frame;
        enum class Draw { No, Claimed, Taken } draw = Draw::No;
        {
          std::unique_lock lock(mutex);
          auto deadline = waiting_since + Patience(frame_cpu_ns, next_write == job.first);
          ready.wait_until(
              lock,
              std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)),
              [&] { return stop || done.count(next_write); });
          if (Interrupted()) stop = true;
          if (stop) break;
          if (auto it = done.find(next_write); it != done.end()) {
            frame = std::move(it->second);
            done.erase(it);
          } else if (next_claim == next_write) {
            ++next_claim;  // no worker has it: claim it
            draw = Draw::Claimed;
          } else if (std::chrono::steady_clock::now() >= deadline) {
            draw = Draw::Taken;  // a worker has it but is slow: take it over
          } else {
            continue;
          }
        }
        if (draw == Draw::Taken) wanted_from.store(next_write + 1, std::memory_order_relaxed);
        if (draw != Draw::No) {
          if (!own) own.emplace(sprites);
          frame = std::move(*render(*own, next_write, /*claimer=*/draw == Draw::Claimed));
        }
        if (encoder) ahead.keep();
        if (encoder && frame.repeat) {
          if (!last.impl()) throw std::logic_error("a repeated frame before any frame");
          encoder->write(last.share(), pass);
        } else if (encoder) {
          // Kept only for a hold, in a place of the window, so that no more frames are in memory
          last = repeats_previous(next_write + 1) ? frame.frame.share() : PreparedFrame();
          encoder->write(std::move(frame.frame), pass);
        }
        {
          std::lock_guard lock(mutex);
          held = last.impl() ? 1 : 0;
          done.erase(next_write);  // a worker's copy of a frame drawn here
          ++next_write;
        }
        waiting_since = std::chrono::steady_clock::now();
        room.notify_all();
        progress->Advance();
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
    {
      std::lock_guard lock(mutex);
      stop = stop || failure;
    }
    room.notify_all();
    for (ThreadReserve::Task& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    ThrowIfInterrupted();
    if (encoder) encoder->end_pass(pass);
  }
  if (progress) progress->Finish();
  RenderStats stats;
  stats.frames = total;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace warpreel
