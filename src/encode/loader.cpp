// warpreel's side of the encode API: each call loads the encoder module once (beside the
// executable, or in ../lib/warpreel) and goes through its table. See encode/module.h.
#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <future>
#include <mutex>

#include <fmt/format.h>

#include "encode/join.h"
#include "encode/module.h"

namespace warpreel {
namespace {

std::filesystem::path ExecutableDir() {
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

const EncodeApi& Api() {
  static const EncodeApi* api = nullptr;
  static std::string failure;
  static std::once_flag once;
  std::call_once(once, [] {
    std::filesystem::path dir = ExecutableDir();
    std::vector<std::filesystem::path> candidates;
    if (!dir.empty()) {
      candidates.push_back(dir / kEncodeModuleFile);
      candidates.push_back(dir / ".." / "lib" / "warpreel" / kEncodeModuleFile);
    }
    std::string tried;
    for (const std::filesystem::path& path : candidates) {
      if (!std::filesystem::exists(path)) {
        tried += fmt::format("{}{}", tried.empty() ? "" : ", ", path.string());
        continue;
      }
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        failure = fmt::format("cannot load the video module {}: {}", path.string(), dlerror());
        return;
      }
      auto entry = reinterpret_cast<const EncodeApi* (*)()>(dlsym(handle, kEncodeApiSymbol));
      const EncodeApi* table = entry ? entry() : nullptr;
      if (!table || table->version != kEncodeApiVersion) {
        failure = fmt::format("{} is from another build of warpreel (rebuild both)", path.string());
        return;
      }
      api = table;
      return;
    }
    failure = fmt::format("the video module {} is missing (looked for {}); it is built beside warpreel",
                          kEncodeModuleFile, tried);
  });
  if (!api) throw EncodeError(failure);
  return *api;
}

}  // namespace

void PreloadEncodeModule() {
  // Loading and relocating the module and libav's 130-odd libraries takes 60-80 ms of one core;
  // started at once, it runs while the scene is read and laid out instead of after. (While it
  // runs, a thread's first thread_local with a destructor waits for it: glibc registers those
  // under the loader's lock.) The future waits for the thread at exit.
  static std::future<void> loading = std::async(std::launch::async, [] {
    try {
      (void)Api();
    } catch (const EncodeError&) {
      // reported by the open that needs the module
    }
  });
}

std::unique_ptr<VideoEncoder> VideoEncoder::Open(const std::string& path, VideoFormat format,
                                                 const EncodeSettings& settings) {
  return Api().open_encoder(path, format, settings);
}

VideoInfo ProbeVideo(const std::string& path, bool decode_frames) { return Api().probe_video(path, decode_frames); }

std::vector<std::vector<std::uint8_t>> DecodeFramesRgb(const std::string& path, int max_frames) {
  return Api().decode_frames_rgb(path, max_frames);
}

void JoinVideos(const std::vector<std::string>& inputs, const std::string& output) {
  Api().join_videos(inputs, output);
}

std::unique_ptr<VideoReader::Impl> OpenVideoReader(const std::string& path, bool rgb) {
  return Api().open_video_reader(path, rgb);
}

VideoComparison CompareVideos(const std::string& a, const std::string& b, bool rgb) {
  return Api().compare_videos(a, b, rgb);
}

}  // namespace warpreel
