// Damage tracking: a frame drawn over the last one clears only the tiles that one drew on, and
// the YUV conversion converts only the dirty tiles. Both must give exactly the bytes of a frame
// drawn on a fresh surface and converted whole, for every built-in scene and for items chosen to
// reach past their nominal boxes (miters, rims, glyph edges, the frame's edges).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "encode/yuv.h"
#include "render/compose.h"
#include "render/raster.h"
#include "scene/load.h"

using namespace warpreel;

namespace {

/// The number of pixels in clean tiles that are not the background (0 when the claim holds).
int BrokenClaims(const Image& im) {
  const Damage& d = im.damage;
  int broken = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (!d.dirty(x / Damage::kTileWidth, y / Damage::kTileHeight) &&
          im.pixel(x, y) != d.background)
        ++broken;
  return broken;
}

struct Yuv {
  std::vector<std::uint8_t> y, u, v;
  friend bool operator==(const Yuv&, const Yuv&) = default;
};

/// Converts im into out (resized to fit: its bytes are kept when it already fits), trusting
/// previous for what out holds.
void ConvertInto(const Image& im, YuvPath path, const Damage* damage, Yuv& out,
                 const Damage* previous = nullptr) {
  out.y.resize(std::size_t(im.width) * im.height);
  out.u.resize(std::size_t(im.width / 2) * (im.height / 2));
  out.v.resize(out.u.size());
  YuvPlanes planes;
  planes.data[0] = out.y.data(), planes.data[1] = out.u.data(), planes.data[2] = out.v.data();
  planes.linesize[0] = im.width, planes.linesize[1] = planes.linesize[2] = im.width / 2;
  std::vector<std::uint32_t> scratch;
  ArgbToYuv420(im.pixels.data(), im.stride, im.width, im.height, planes, scratch, path, damage,
               previous);
}

Yuv Convert(const Image& im, YuvPath path, const Damage* damage) {
  Yuv out;
  ConvertInto(im, path, damage, out);
  return out;
}

/// A YUV buffer converted into frame after frame, as the encoder's reused buffers are, with the
/// record of the damage that last wrote it.
struct ReusedYuv {
  Yuv yuv;
  Damage history;  // not known: a fresh buffer

  /// Converts im over what the buffer holds; a new size starts a fresh buffer.
  const Yuv& convert(const Image& im, YuvPath path) {
    if (history.known && (history.width != im.width || history.height != im.height))
      yuv = {}, history = {};
    ConvertInto(im, path, &im.damage, yuv, &history);
    history = im.damage;
    return yuv;
  }
};

/// Draws the lists in order on one rasterizer and checks each frame against a fresh one.
void CheckSequence(const std::vector<DrawList>& lists) {
  Rasterizer reused;
  ReusedYuv fast, portable;
  for (std::size_t i = 0; i < lists.size(); ++i) {
    INFO("frame " << i << " of " << lists.size());
    const Image& image = reused.draw(lists[i]);
    Rasterizer fresh;
    const Image& whole = fresh.draw(lists[i]);
    REQUIRE(image.damage.known);
    CHECK(image.pixels == whole.pixels);
    CHECK(BrokenClaims(image) == 0);
    const Yuv all = Convert(whole, YuvPath::Portable, nullptr);
    CHECK(Convert(image, YuvPath::Fastest, &image.damage) == all);
    CHECK(Convert(image, YuvPath::Portable, &image.damage) == all);
    CHECK(fast.convert(image, YuvPath::Fastest) == all);
    CHECK(portable.convert(image, YuvPath::Portable) == all);
  }
}

/// Items that move from frame to frame, bright on a dark background: dots with rims, thick
/// polylines with sharp (mitred) and dashed corners, rectangles and labels, some over the edges.
DrawList RandomList(std::mt19937& rng, int width, int height, Rgba background) {
  std::uniform_real_distribution<float> u(0, 1);
  const auto point = [&] { return Vec2f(u(rng) * (width + 40) - 20, u(rng) * (height + 40) - 20); };
  DrawList list;
  list.width = width, list.height = height, list.background = background;
  list.items.reserve(16);
  DotBatch dots;
  dots.outline = 0.8f;
  for (int i = 0; i < 60; ++i)
    dots.dots.push_back({point(), 0.5f + 8 * u(rng), {u(rng), 1, u(rng), 1}});
  list.items.push_back(dots);
  for (int i = 0; i < 4; ++i) {
    const Vec2f a = point();
    // a spike: two long segments meeting at a sharp angle, where the miter reaches farthest
    std::vector<Vec2f> spike = {a, a + Vec2f(60 * u(rng), 8 * u(rng)),
                                a + Vec2f(120 * u(rng), 2 * u(rng))};
    const float width = 1 + 7 * u(rng);
    // still ones through a coverage mask, the others drawn by the line raster
    list.items.emplace_back(
        Polyline{std::move(spike), {1, 1, 1, 1}, width, i % 2 == 1, i == 3 ? 5.0f : 0.0f, i < 2});
  }
  for (int i = 0; i < 2; ++i) {
    // a filled cell of a warped grid, outlined or not
    Polyline cell{{point(), point(), point(), point()}, {1, 1, 1, 1}, i == 0 ? 0.0f : 1.5f, true};
    cell.fill = {0.2f, 0.8f, u(rng), 0.45f};
    list.items.emplace_back(std::move(cell));
  }
  for (int i = 0; i < 3; ++i) {
    const Rect rect{point(), point(), {1, 0.5f, 0, 0.7f}};
    list.items.emplace_back(std::in_place_type<Rect>, rect);
  }
  const TextAnchor anchors[] = {TextAnchor::Left, TextAnchor::Center, TextAnchor::Right};
  for (int i = 0; i < 3; ++i) {
    Text text;
    text.p = point();
    text.utf8 = i == 1 ? "Ω ∫ jy@|" : "cosine-weighted p(ω) = cos θ / π";
    text.size = 8 + 40 * u(rng);
    text.anchor = anchors[i];
    text.bold = i == 2;
    list.items.push_back(text);
  }
  return list;
}

/// Pixels of the background colour, with random pixels in tiles of a random density (and in
/// every tile of the first and last tile column and row at density 1).
Image RandomTiles(int width, int height, double density, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const std::uint32_t background = 0xff12141a;
  Image im;
  im.width = width, im.height = height, im.stride = 4 * width;
  im.pixels.resize(std::size_t(im.stride) * height);
  im.damage.reset(width, height, background);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      std::memcpy(&im.pixels[std::size_t(y) * im.stride + 4 * x], &background, 4);
  std::bernoulli_distribution dirty(density);
  for (int r = 0; r < im.damage.rows; ++r)
    for (int c = 0; c < im.damage.columns; ++c) {
      if (!dirty(rng)) continue;
      const int x0 = c * Damage::kTileWidth, y0 = r * Damage::kTileHeight;
      im.damage.mark(x0, y0, x0 + Damage::kTileWidth, y0 + Damage::kTileHeight);
      // Random pixels right up to the tile's edges, where a too-short margin would show
      for (int y = y0; y < std::min(height, y0 + Damage::kTileHeight); ++y)
        for (int x = x0; x < std::min(width, x0 + Damage::kTileWidth); ++x) {
          const std::uint32_t p = 0xff000000u | (rng() & 0xffffff);
          std::memcpy(&im.pixels[std::size_t(y) * im.stride + 4 * x], &p, 4);
        }
    }
  return im;
}

}  // namespace

TEST_CASE("converting only the dirty tiles gives the bytes of converting the whole frame",
          "[encode][yuv]") {
  // Widths with a partial last tile (854 = 26 x 32 + 22) and heights with a partial last tile
  // row; densities from one tile in a few to all of them
  for (auto [w, h] : {std::pair{1920, 48}, std::pair{854, 30}, std::pair{66, 10}, std::pair{2, 2},
                      std::pair{100, 18}})
    for (double density : {0.0, 0.03, 0.2, 0.6, 1.0}) {
      INFO(w << "x" << h << " at density " << density);
      const Image im =
          RandomTiles(w, h, density, static_cast<std::uint32_t>(w * 7 + h + density * 100));
      REQUIRE(BrokenClaims(im) == 0);
      const Yuv all = Convert(im, YuvPath::Portable, nullptr);
      CHECK(Convert(im, YuvPath::Fastest, &im.damage) == all);
      CHECK(Convert(im, YuvPath::Portable, &im.damage) == all);
    }
}

TEST_CASE("a buffer converted into again is left as it is only where it holds the background",
          "[encode][yuv]") {
  // Frames of random dirty tiles in turn into one buffer: sparse after dense, dense after
  // sparse, all clean, and a frame with no damage (converted whole) in between
  for (auto [w, h] : {std::pair{1920, 48}, std::pair{854, 30}, std::pair{100, 18}}) {
    ReusedYuv reused;
    int k = 0;
    for (double density : {0.6, 0.03, 0.2, 1.0, 0.0, 0.5, 0.05, 0.05}) {
      INFO(w << "x" << h << ", frame " << k << " at density " << density);
      Image im = RandomTiles(w, h, density, static_cast<std::uint32_t>(w + 31 * k++));
      if (k == 6) im.damage.known = false;
      const Yuv all = Convert(im, YuvPath::Portable, nullptr);
      CHECK(reused.convert(im, YuvPath::Fastest) == all);
    }
  }
  // A previous frame on another background, or of another size, is no claim about the buffer
  Image dark = RandomTiles(96, 16, 0.1, 1), light = dark;
  for (std::size_t i = 0; i < light.pixels.size(); ++i)
    if (i % 4 != 3) light.pixels[i] ^= 0x3f;  // B, G, R
  light.damage.background ^= 0x003f3f3f;
  Yuv out;
  ConvertInto(dark, YuvPath::Fastest, &dark.damage, out);
  ConvertInto(light, YuvPath::Fastest, &light.damage, out, &dark.damage);
  CHECK(out == Convert(light, YuvPath::Portable, nullptr));
  Damage other = light.damage;
  other.reset(64, 16, light.damage.background);
  ConvertInto(dark, YuvPath::Fastest, &dark.damage, out);
  ConvertInto(light, YuvPath::Fastest, &light.damage, out, &other);
  CHECK(out == Convert(light, YuvPath::Portable, nullptr));
}

TEST_CASE("a damage that does not fit the frame is ignored, not trusted", "[encode][yuv]") {
  Image im = RandomTiles(96, 16, 0.5, 3);
  const Yuv all = Convert(im, YuvPath::Portable, nullptr);
  Damage wrong = im.damage;
  wrong.reset(64, 16, wrong.background);  // all clean, but for another size
  CHECK(Convert(im, YuvPath::Fastest, &wrong) == all);
  wrong = im.damage;
  wrong.known = false;
  std::fill(wrong.tiles.begin(), wrong.tiles.end(), 0);
  CHECK(Convert(im, YuvPath::Fastest, &wrong) == all);
}

TEST_CASE("items drawn over earlier frames leave the pixels of a fresh drawing", "[render]") {
  std::mt19937 rng(5);
  std::vector<DrawList> lists;
  for (int i = 0; i < 12; ++i) lists.push_back(RandomList(rng, 320, 200, {0.07f, 0.08f, 0.10f, 1}));
  // A new background, then a new size: both start from a whole clear
  for (int i = 0; i < 3; ++i) lists.push_back(RandomList(rng, 320, 200, {0.9f, 0.9f, 0.85f, 1}));
  for (int i = 0; i < 3; ++i) lists.push_back(RandomList(rng, 250, 142, {0.9f, 0.9f, 0.85f, 1}));
  lists.push_back(RandomList(rng, 250, 142, {0.9f, 0.9f, 0.85f, 1}));
  lists.back().items.clear();  // nothing drawn: everything cleared
  // A still outline that stays while its colour fades, as a cached coverage mask draws it
  std::vector<Vec2f> circle;
  for (int i = 0; i < 64; ++i)
    circle.push_back({float(125 + 50 * std::cos(i / 64.0 * 6.2831853)),
                      float(71 + 50 * std::sin(i / 64.0 * 6.2831853))});
  for (int i = 0; i < 5; ++i) {
    lists.push_back(RandomList(rng, 250, 142, {0.07f, 0.08f, 0.10f, 1}));
    const Rgba fading{0.6f, 0.65f, 0.7f, 0.2f * (i + 1)};
    lists.back().items.insert(lists.back().items.begin(),
                              DrawItem(Polyline{circle, fading, 1.6f, true, 0, true}));
  }
  CheckSequence(lists);
}

TEST_CASE("tiles cleared at the frame's right edge, narrower than others, leave fresh pixels",
          "[render]") {
  // 236 = 7 tiles + 12 columns, 246 = 7 + 22: a run of dirty tiles that is the last one alone is
  // 12 or 22 pixels wide (the clear's short and overlapping stores), and runs that end there
  std::mt19937 rng(11);
  std::vector<DrawList> lists;
  for (int width : {236, 246}) {
    for (int i = 0; i < 4; ++i) {
      lists.push_back(RandomList(rng, width, 40, {0.07f, 0.08f, 0.10f, 1}));
      DrawList& edge = lists.emplace_back();
      edge.width = width, edge.height = 40, edge.background = {0.07f, 0.08f, 0.10f, 1};
      // in the last tile only, to the last pixel and past it
      const float x = float(width - 6 - 3 * i);
      edge.items.emplace_back(
          std::in_place_type<Rect>,
          Rect{{x, 3.0f + 7 * i}, {float(width + 1), 12.0f + 7 * i}, {1, 0.5f, 0, 1}});
    }
  }
  CheckSequence(lists);
}

TEST_CASE("every built-in scene's frames, drawn in sequence, match fresh drawings", "[render]") {
  for (const std::string& name : BuiltinSceneNames()) {
    INFO(name);
    Scene scene = LoadScene(name, {"points.count=1500"});
    StageCache cache(scene);
    Composer composer(cache, 480, 270);
    std::vector<DrawList> lists;
    for (int k = 0; k <= 8; ++k) lists.push_back(composer.frame(composer.duration() * k / 8));
    CheckSequence(lists);
  }
}
