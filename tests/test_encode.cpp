// The encoders as a user sees their files: what ffprobe and libavformat read back, byte-identical
// reruns, exact frame counts and durations, and the colour matrix players will assume.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <link.h>
#include <unistd.h>

#include <fmt/format.h>

#include "encode/encoder.h"
#include "encode/join.h"
#include "encode/probe.h"

namespace fs = std::filesystem;
using namespace warpreel;

namespace {

/// A frame in Cairo's ARGB32 layout: native-endian 0xAARRGGBB words, opaque.
struct Image {
  int width, height;
  std::vector<std::uint32_t> pixels;
  FrameView view() const {
    return {reinterpret_cast<const std::uint8_t*>(pixels.data()), width * 4, width, height};
  }
};

std::uint32_t Argb(int r, int g, int b) {
  return 0xFF000000u | static_cast<std::uint32_t>(r) << 16 | static_cast<std::uint32_t>(g) << 8 |
         static_cast<std::uint32_t>(b);
}

/// A diagonal gradient sliding by 3 pixels a frame, with a white square crossing it.
std::vector<Image> MovingGradient(int width, int height, int count, int first = 0) {
  std::vector<Image> frames;
  for (int t = first; t < first + count; ++t) {
    Image image{width, height, std::vector<std::uint32_t>(std::size_t(width) * height)};
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const bool square = std::abs(x - 2 * t % width) < 5 && std::abs(y - height / 2) < 5;
        image.pixels[std::size_t(y) * width + x] =
            square ? Argb(255, 255, 255)
                   : Argb((x + 3 * t) * 4 % 256, y * 255 / height, (x + y + t) % 256);
      }
    frames.push_back(std::move(image));
  }
  return frames;
}

Image Solid(int width, int height, std::uint32_t argb) {
  return {width, height, std::vector<std::uint32_t>(std::size_t(width) * height, argb)};
}

/// Feeds the frames through every pass, as the renderer does.
void Encode(const fs::path& path, VideoFormat format, const EncodeSettings& settings,
            const std::vector<Image>& frames) {
  auto encoder = VideoEncoder::Open(path.string(), format, settings);
  for (int pass = 0; pass < encoder->passes(); ++pass) {
    auto converter = encoder->make_converter(pass);
    for (const Image& image : frames) encoder->write(converter->convert(image.view()), pass);
    encoder->end_pass(pass);
  }
}

/// A fresh folder per test, removed afterwards.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / fmt::format("warpreel_encode_{}_{}", name, ::getpid())) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path operator/(const std::string& file) const { return path / file; }
};

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// ffprobe's own view of the stream, as an independent reader ("" if ffprobe is missing).
std::string FfprobeStream(const fs::path& path) {
  const std::string command = fmt::format(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,pix_fmt,nb_read_frames,color_space -of default=nw=1 '{}' 2>/dev/null",
      path.string());
  std::string out;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    ::pclose(pipe);
  }
  return out;
}

/// Whether a shared library whose path contains name is loaded in this process.
bool Loaded(const std::string& name) {
  struct Search {
    const std::string* name;
    bool found = false;
  } search{&name};
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) {
        auto* s = static_cast<Search*>(data);
        if (info->dlpi_name && std::string(info->dlpi_name).find(*s->name) != std::string::npos)
          s->found = true;
        return 0;
      },
      &search);
  return search.found;
}

EncodeSettings Small(int fps = 15) {
  EncodeSettings settings;
  settings.width = 64;
  settings.height = 48;
  settings.fps = fps;
  settings.preset = "veryfast";
  return settings;
}

}  // namespace

TEST_CASE("output format follows the extension", "[encode]") {
  CHECK(VideoFormatFromPath("a/b.mp4") == VideoFormat::Mp4);
  CHECK(VideoFormatFromPath("B.WEBM") == VideoFormat::Webm);
  CHECK(VideoFormatFromPath("x.gif") == VideoFormat::Gif);
  CHECK(VideoFormatFromPath("-") == VideoFormat::Y4m);
  CHECK(VideoFormatFromPath("clip.y4m") == VideoFormat::Y4m);
  CHECK_FALSE(VideoFormatFromPath("clip.avi").has_value());
  CHECK_FALSE(VideoFormatFromPath("clip").has_value());
}

TEST_CASE("MP4 is browser H.264: yuv420p, bt709, exact frame count and duration", "[encode]") {
  TempDir dir("mp4");
  // The renderer writes to a temporary name; the format must not come from it.
  const fs::path path = dir / "clip.mp4.tmp-1234";
  Encode(path, VideoFormat::Mp4, Small(15), MovingGradient(64, 48, 20));

  const VideoInfo info = ProbeVideo(path.string(), /*decode_frames=*/true);
  CHECK(info.codec == "h264");
  CHECK(info.pix_fmt == "yuv420p");
  CHECK(info.width == 64);
  CHECK(info.height == 48);
  CHECK(info.frames == 20);
  CHECK(info.duration_s == Approx(20.0 / 15).margin(1e-6));
  CHECK(info.fps == Approx(15));
  CHECK(info.color_space == "bt709");
  CHECK(ProbeVideo(path.string()).frames == 20);

  const std::string ffprobe = FfprobeStream(path);
  if (!ffprobe.empty()) {
    CHECK(ffprobe.find("codec_name=h264") != std::string::npos);
    CHECK(ffprobe.find("pix_fmt=yuv420p") != std::string::npos);
    CHECK(ffprobe.find("color_space=bt709") != std::string::npos);
    CHECK(ffprobe.find("nb_read_frames=20") != std::string::npos);
  }
  // +faststart: the index (moov) comes before the media data (mdat), so browsers start at once.
  const std::string bytes = ReadBytes(path);
  CHECK(bytes.find("moov") < bytes.find("mdat"));
}

TEST_CASE("the same frames give the same bytes", "[encode]") {
  TempDir dir("bitexact");
  // 128 px wide: below that x264 (0.164) reads memory it never wrote, and its bytes follow the
  // heap's contents (ffmpeg alone, one thread, 64x48 or 112x80: a different file for each
  // glibc.malloc.perturb byte; from 128 px wide, one file), here the second encode's
  const auto frames = MovingGradient(128, 64, 12);
  for (VideoFormat format : {VideoFormat::Mp4, VideoFormat::Webm, VideoFormat::Gif}) {
    const std::string ext(VideoFormatName(format));
    EncodeSettings settings = Small();
    settings.width = 128, settings.height = 64;
    Encode(dir / ("a." + ext), format, settings, frames);
    Encode(dir / ("b." + ext), format, settings, frames);
    const std::string a = ReadBytes(dir / ("a." + ext)), b = ReadBytes(dir / ("b." + ext));
    INFO(ext);
    CHECK(a.size() > 100);
    CHECK(a == b);
  }
}

TEST_CASE("x264 keeps a lookahead at its presets but the two fastest, unless told 0", "[encode]") {
  warpreel::EncodeSettings s;
  for (const char* preset : {"ultrafast", "superfast"}) {
    s.preset = preset;
    CHECK_FALSE(warpreel::X264KeepsLookahead(s));
  }
  for (const char* preset : {"veryfast", "faster", "fast", "medium", "slow", "veryslow"}) {
    s.preset = preset;
    CHECK(warpreel::X264KeepsLookahead(s));
  }
  s.lookahead = 0;
  CHECK_FALSE(warpreel::X264KeepsLookahead(s));
  s.preset = "ultrafast", s.lookahead = 12;
  CHECK(warpreel::X264KeepsLookahead(s));
}

TEST_CASE("the lookahead setting reaches x264", "[encode]") {
  TempDir dir("lookahead");
  const auto frames = MovingGradient(64, 48, 30);
  EncodeSettings deep = Small(), none = Small();
  deep.preset = none.preset = "medium";
  none.lookahead = 0;  // no macroblock tree: a different rate control, so other bytes
  Encode(dir / "deep.mp4", VideoFormat::Mp4, deep, frames);
  Encode(dir / "none.mp4", VideoFormat::Mp4, none, frames);
  CHECK(ReadBytes(dir / "deep.mp4") != ReadBytes(dir / "none.mp4"));
  CHECK(ProbeVideo((dir / "none.mp4").string()).frames == 30);
}

TEST_CASE("WebM is VP9 with every frame, and yuv444p on request", "[encode]") {
  TempDir dir("webm");
  EncodeSettings settings = Small(20);
  Encode(dir / "clip.webm", VideoFormat::Webm, settings, MovingGradient(64, 48, 10));
  VideoInfo info = ProbeVideo((dir / "clip.webm").string(), true);
  CHECK(info.codec == "vp9");
  CHECK(info.pix_fmt == "yuv420p");
  CHECK(info.frames == 10);
  CHECK(info.duration_s == Approx(0.5).margin(1e-3));

  settings.yuv444 = true;
  settings.width = 63;  // no chroma subsampling, so odd sizes are fine
  Encode(dir / "full.webm", VideoFormat::Webm, settings, MovingGradient(63, 48, 4));
  info = ProbeVideo((dir / "full.webm").string(), true);
  CHECK(info.pix_fmt == "yuv444p");
  CHECK(info.frames == 4);
}

TEST_CASE("GIF loops forever with exact delays and one palette for all frames", "[encode]") {
  TempDir dir("gif");
  Encode(dir / "clip.gif", VideoFormat::Gif, Small(10), MovingGradient(64, 48, 20));
  const std::string bytes = ReadBytes(dir / "clip.gif");
  // NETSCAPE2.0 application extension: sub-block of 3 bytes, id 1, loop count 0 (infinite).
  CHECK(bytes.find(std::string("NETSCAPE2.0\x03\x01\x00\x00", 15)) != std::string::npos);
  VideoInfo info = ProbeVideo((dir / "clip.gif").string(), true);
  CHECK(info.codec == "gif");
  CHECK(info.frames == 20);
  CHECK(info.duration_s == Approx(2.0).margin(1e-6));

  // 15 fps is not a whole number of 1/100 s; the total still lands on the nearest 1/100 s.
  Encode(dir / "fifteen.gif", VideoFormat::Gif, Small(15), MovingGradient(64, 48, 20));
  info = ProbeVideo((dir / "fifteen.gif").string(), true);
  CHECK(info.frames == 20);
  CHECK(info.duration_s == Approx(1.33).margin(1e-6));

  // Four flat colours fit the palette exactly, so no dithering shows: the decoded pixels match.
  Image quads = Solid(64, 48, Argb(20, 40, 200));
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x)
      if (x >= 32 || y >= 24)
        quads.pixels[std::size_t(y) * 64 + x] = x >= 32 && y >= 24 ? Argb(250, 250, 250)
                                                : x >= 32          ? Argb(200, 30, 30)
                                                                   : Argb(0, 0, 0);
  Encode(dir / "quads.gif", VideoFormat::Gif, Small(10), {quads, quads});
  const auto decoded = DecodeFramesRgb((dir / "quads.gif").string());
  REQUIRE(decoded.size() == 2);
  for (const auto& rgb : decoded)
    for (int i : {0, 40, 63, 64 * 47, 64 * 48 - 1}) {
      const std::uint32_t p = quads.pixels[i];
      INFO("pixel " << i);
      CHECK(int(rgb[3 * i]) == int(p >> 16 & 0xFF));
      CHECK(int(rgb[3 * i + 1]) == int(p >> 8 & 0xFF));
      CHECK(int(rgb[3 * i + 2]) == int(p & 0xFF));
    }
}

// (ctest runs each test case in a process of its own, so nothing before this one wrote a GIF)
TEST_CASE("libavfilter and its libraries are loaded for a GIF only", "[encode]") {
  TempDir dir("filters");
  Encode(dir / "clip.mp4", VideoFormat::Mp4, Small(10), MovingGradient(64, 48, 3));
  CHECK(Loaded("libx264"));
  CHECK_FALSE(Loaded("libavfilter"));
  Encode(dir / "clip.gif", VideoFormat::Gif, Small(10), MovingGradient(64, 48, 3));
  CHECK(Loaded("libavfilter"));
  CHECK(ProbeVideo((dir / "clip.gif").string(), true).frames == 3);
}

TEST_CASE("GIF refuses rates its 1/100 s delays cannot play", "[encode]") {
  TempDir dir("gif60");
  CHECK_THROWS_WITH(VideoEncoder::Open((dir / "x.gif").string(), VideoFormat::Gif, Small(60)),
                    Catch::Contains("--fps 50"));
  EncodeSettings settings = Small(10);
  settings.gif_dither = "blue_noise";
  CHECK_THROWS_WITH(VideoEncoder::Open((dir / "x.gif").string(), VideoFormat::Gif, settings),
                    Catch::Contains("sierra2_4a"));
}

TEST_CASE("Y4M holds raw BT.709 limited-range 4:2:0 planes", "[encode]") {
  TempDir dir("y4m");
  const Image red = Solid(64, 48, Argb(255, 0, 0));
  Encode(dir / "red.y4m", VideoFormat::Y4m, Small(15), {red, red, red});
  const std::string bytes = ReadBytes(dir / "red.y4m");
  const std::string header =
      "YUV4MPEG2 W64 H48 F15:1 Ip A1:1 C420mpeg2 XYSCSS=420MPEG2 XCOLORRANGE=LIMITED\n";
  REQUIRE(bytes.substr(0, header.size()) == header);
  const std::size_t frame_bytes = 6 + 64 * 48 * 3 / 2;
  REQUIRE(bytes.size() == header.size() + 3 * frame_bytes);
  CHECK(bytes.substr(header.size(), 6) == "FRAME\n");
  // BT.709 red: Y = 16 + 219 * 0.2126 = 62.6, Cb = 128 - 112 * 0.2126 / 0.9278 = 102.3,
  // Cr = 128 + 112 = 240. BT.601 would give Y = 81, Cb = 90.
  const auto* y = reinterpret_cast<const std::uint8_t*>(bytes.data() + header.size() + 6);
  CHECK(int(y[64 * 20 + 10]) == Approx(63).margin(1));
  CHECK(int(y[64 * 48 + 100]) == Approx(102).margin(1));
  CHECK(int(y[64 * 48 + 32 * 24 + 100]) == Approx(240).margin(1));

  // ffmpeg reads it back as the same frames.
  const VideoInfo info = ProbeVideo((dir / "red.y4m").string(), true);
  CHECK(info.frames == 3);
  CHECK(info.pix_fmt == "yuv420p");
}

TEST_CASE("MP4 colours survive the round trip through BT.709", "[encode]") {
  TempDir dir("colour");
  const std::uint32_t colours[] = {Argb(255, 0, 0), Argb(0, 255, 0), Argb(30, 60, 220)};
  for (std::uint32_t c : colours) {
    Encode(dir / "c.mp4", VideoFormat::Mp4, Small(), {Solid(64, 48, c)});
    const auto rgb = DecodeFramesRgb((dir / "c.mp4").string(), 1);
    REQUIRE(rgb.size() == 1);
    const std::size_t centre = 3 * (24 * 64 + 32);
    INFO(fmt::format("colour {:06x} decoded {} {} {}", c & 0xFFFFFF, rgb[0][centre],
                     rgb[0][centre + 1], rgb[0][centre + 2]));
    CHECK(std::abs(int(rgb[0][centre]) - int(c >> 16 & 0xFF)) <= 4);
    CHECK(std::abs(int(rgb[0][centre + 1]) - int(c >> 8 & 0xFF)) <= 4);
    CHECK(std::abs(int(rgb[0][centre + 2]) - int(c & 0xFF)) <= 4);
  }
}

TEST_CASE("sizes and frames that cannot be encoded are refused with a reason", "[encode]") {
  TempDir dir("odd");
  EncodeSettings odd = Small();
  odd.width = 63;
  CHECK_THROWS_AS(VideoEncoder::Open((dir / "x.mp4").string(), VideoFormat::Mp4, odd), EncodeError);
  CHECK_THROWS_WITH(VideoEncoder::Open((dir / "x.mp4").string(), VideoFormat::Mp4, odd),
                    Catch::Contains("even") && Catch::Contains("64x48"));
  CHECK_THROWS_AS(VideoEncoder::Open((dir / "x.y4m").string(), VideoFormat::Y4m, odd), EncodeError);
  CHECK_THROWS_AS(VideoEncoder::Open((dir / "x.webm").string(), VideoFormat::Webm, odd),
                  EncodeError);

  auto encoder = VideoEncoder::Open((dir / "x.mp4").string(), VideoFormat::Mp4, Small());
  const Image wrong = Solid(32, 24, Argb(0, 0, 0));
  CHECK_THROWS_WITH(encoder->make_converter(0)->convert(wrong.view()), Catch::Contains("32x24"));

  EncodeSettings bad_preset = Small();
  bad_preset.preset = "warp9";
  CHECK_THROWS_AS(VideoEncoder::Open((dir / "y.mp4").string(), VideoFormat::Mp4, bad_preset),
                  EncodeError);
  CHECK_THROWS_WITH(VideoEncoder::Open((dir / "y.webm").string(), VideoFormat::Webm, bad_preset),
                    Catch::Contains("unknown preset"));
  CHECK_THROWS_AS(
      VideoEncoder::Open((dir / "no/such/dir/x.mp4").string(), VideoFormat::Mp4, Small()),
      EncodeError);
}

TEST_CASE("segments rendered with --frames A:B join into the whole render", "[encode]") {
  TempDir dir("join");
  for (VideoFormat format : {VideoFormat::Mp4, VideoFormat::Webm}) {
    const std::string ext(VideoFormatName(format));
    INFO(ext);
    Encode(dir / ("whole." + ext), format, Small(), MovingGradient(64, 48, 12));
    Encode(dir / ("a." + ext), format, Small(), MovingGradient(64, 48, 7, 0));
    Encode(dir / ("b." + ext), format, Small(), MovingGradient(64, 48, 5, 7));
    JoinVideos({(dir / ("a." + ext)).string(), (dir / ("b." + ext)).string()},
               (dir / ("joined." + ext)).string());
    // The segments are independent encodes (each opens with a keyframe), so their packets are
    // not the whole render's; what must match is what a player sees: every frame, decodable,
    // at the whole render's times.
    const VideoInfo whole = ProbeVideo((dir / ("whole." + ext)).string(), true);
    const VideoInfo joined = ProbeVideo((dir / ("joined." + ext)).string(), true);
    CHECK(joined.codec == whole.codec);
    CHECK(joined.frames == 12);
    CHECK(joined.frames == whole.frames);
    CHECK(joined.duration_s == Approx(whole.duration_s).margin(1e-3));
    CHECK(joined.duration_s == Approx(12.0 / 15).margin(1e-3));
    CHECK(DecodeFramesRgb((dir / ("joined." + ext)).string()).size() == 12);
  }
  // A segment of another size cannot be spliced in without re-encoding.
  EncodeSettings other = Small();
  other.width = 32;
  Encode(dir / "c.mp4", VideoFormat::Mp4, other, MovingGradient(32, 48, 3));
  CHECK_THROWS_WITH(
      JoinVideos({(dir / "a.mp4").string(), (dir / "c.mp4").string()}, (dir / "bad.mp4").string()),
      Catch::Contains("size"));
}
