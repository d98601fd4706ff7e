#include "app/pipeline.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "app/output.h"
#include "app/progress.h"
#include "render/compose.h"
#include "render/raster.h"
#include "render/svg.h"

namespace warpreel {
namespace {

// Frames that may be finished ahead of the one the encoder waits for, per worker.
constexpr int kWindowPerThread = 3;

std::string FramePath(const std::string& dir, int frame, const char* ext) {
  return (std::filesystem::path(dir) / fmt::format("frame_{:05d}.{}", frame, ext)).string();
}

}  // namespace

RenderStats RunRender(const RenderJob& job) {
  auto start = std::chrono::steady_clock::now();
  StageCache cache(*job.scene);
  Composer composer(cache, job.width, job.height);
  // Opening x264 takes 15-35 ms, and a worker's first frame (fonts, dot sprites) as long: the
  // encoder opens on a thread of its own while the workers draw, and they take their converters
  // once it is open.
  std::future<std::unique_ptr<VideoEncoder>> opening;
  if (job.format) {
    EncodeSettings settings = job.encode;
    settings.width = job.width, settings.height = job.height, settings.fps = job.fps;
    opening = std::async(std::launch::async,
                         [&job, settings] { return VideoEncoder::Open(job.video_path, *job.format, settings); });
  }
  std::promise<VideoEncoder*> opened;
  const std::shared_future<VideoEncoder*> encoder_ready = opened.get_future().share();
  std::unique_ptr<VideoEncoder> encoder;
  int passes = 1;  // the encoder's, once it is open
  int total = job.last - job.first;
  int threads = std::max(1, std::min(job.threads, total));
  std::optional<Progress> progress;

  for (int pass = 0; pass < passes; ++pass) {
    std::mutex mutex;
    std::condition_variable ready, room;
    std::map<int, PreparedFrame> done;  // finished frames waiting for their turn
    int next_claim = job.first, next_write = job.first;
    std::exception_ptr failure;
    bool stop = false;
    int window = kWindowPerThread * threads;

    auto worker = [&] {
      try {
        Rasterizer rasterizer;
        std::unique_ptr<FrameConverter> converter;
        for (;;) {
          int f;
          {
            std::unique_lock lock(mutex);
            room.wait(lock, [&] { return stop || next_claim < next_write + window; });
            if (stop || next_claim >= job.last) return;
            f = next_claim++;
          }
          DrawList list = composer.frame(static_cast<double>(f) / job.fps);
          PreparedFrame prepared;
          // Per-frame files are written on the first pass only
          if (pass == 0 && !job.svg_dir.empty()) WriteFileAtomically(FramePath(job.svg_dir, f, "svg"), ToSvg(list));
          if (job.format || (pass == 0 && !job.png_dir.empty())) {
            const Image& image = rasterizer.draw(list);
            if (pass == 0 && !job.png_dir.empty()) {
              TempOutput png(FramePath(job.png_dir, f, "png"));
              WritePng(image, png.temp_path());
              png.Commit();
            }
            if (job.format) {
              if (!converter) converter = encoder_ready.get()->make_converter(pass);
              prepared = converter->convert({image.pixels.data(), image.stride, image.width, image.height});
            }
          }
          std::lock_guard lock(mutex);
          done.emplace(f, std::move(prepared));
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

    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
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
      while (next_write < job.last) {
        PreparedFrame frame;
        {
          std::unique_lock lock(mutex);
          ready.wait_for(lock, std::chrono::milliseconds(100), [&] { return stop || done.count(next_write); });
          if (Interrupted()) stop = true;
          if (stop) break;
          auto it = done.find(next_write);
          if (it == done.end()) continue;
          frame = std::move(it->second);
          done.erase(it);
        }
        if (encoder) encoder->write(std::move(frame), pass);
        {
          std::lock_guard lock(mutex);
          ++next_write;
        }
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
    for (std::thread& t : pool) t.join();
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
