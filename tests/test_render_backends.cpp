// The raster and SVG backends: coverage and placement of dots, clipping, determinism, text, and
// an SVG that parses and agrees with the raster.
#include <cairo.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <numeric>
#include <utility>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "render/blend_avx512.h"
#include "render/colormap.h"
#include "render/depth_order.h"
#include "render/dot_blit.h"
#include "render/dot_sprites.h"
#include "render/line_raster.h"
#include "render/raster.h"
#include "render/raster_color.h"
#include "render/raster_text.h"
#include "render/stroke_masks.h"
#include "render/svg.h"
#include "render/svg_xml.h"

using namespace warpreel;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A list on a transparent background, so alpha is exactly the coverage drawn.
DrawList Transparent(int w, int h) {
  DrawList list;
  list.width = w;
  list.height = h;
  list.background = {0, 0, 0, 0};
  return list;
}

/// A width x height frame of opaque grey (each channel grey), no damage known.
Image GreyImage(int width, int height, std::uint8_t grey = 30) {
  Image image{
      width, height, 4 * width, std::vector<std::uint8_t>(std::size_t(4) * width * height), {}};
  for (std::size_t i = 0; i < image.pixels.size(); i += 4)
    image.pixels[i] = image.pixels[i + 1] = image.pixels[i + 2] = grey, image.pixels[i + 3] = 255;
  return image;
}

/// line stroked (or, with fill, filled) by Cairo straight onto a copy of frame cleared to its
/// background.
Image CairoDrawn(const Image& frame, const Polyline& line, bool fill = false) {
  Image theirs = frame;
  for (std::size_t i = 0; i < theirs.pixels.size(); i += 4)
    std::memcpy(&theirs.pixels[i], &theirs.damage.background, 4);
  cairo_surface_t* surface = cairo_image_surface_create_for_data(
      theirs.pixels.data(), CAIRO_FORMAT_ARGB32, theirs.width, theirs.height, theirs.stride);
  cairo_t* cr = cairo_create(surface);
  TracePolyline(cr, line);
  SetSourceColor(cr, fill ? line.fill : line.color);
  fill ? cairo_fill(cr) : cairo_stroke(cr);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  return theirs;
}

DrawList OneDot(Vec2f p, float r, float outline = 0) {
  DrawList list = Transparent(64, 48);
  DotBatch batch;
  batch.dots.push_back({p, r, {1, 1, 1, 1}});
  batch.outline = outline;
  list.items.push_back(batch);
  return list;
}

struct Moments {
  double sum = 0, x = 0, y = 0;
};

/// Total alpha (in units of one fully covered pixel) and its centroid, at pixel centres.
Moments AlphaMoments(const Image& im) {
  Moments m;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const double a = (im.pixel(x, y) >> 24) / 255.0;
      m.sum += a;
      m.x += a * (x + 0.5);
      m.y += a * (y + 0.5);
    }
  if (m.sum > 0) m.x /= m.sum, m.y /= m.sum;
  return m;
}

DrawList ManyDots(int n, float outline, std::uint32_t seed) {
  DrawList list;
  list.width = 1920;
  list.height = 1080;
  std::mt19937 rng(seed);
  const auto u = [&] { return (rng() >> 8) * (1.0f / 16777216.0f); };
  DotBatch batch;
  batch.outline = outline;
  for (int i = 0; i < n; ++i)
    batch.dots.push_back({{u() * 1940 - 10, u() * 1100 - 10}, 2 + 2 * u(), {u(), u(), u(), 1}});
  list.items.push_back(batch);
  return list;
}

std::size_t Count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

/// A minimal XML well-formedness check: balanced, properly nested tags, quoted attributes, no
/// raw '<' or stray '&' in text or values, one root. Returns "" or what is wrong.
std::string XmlProblem(const std::string& s) {
  std::vector<std::string> open;
  int roots = 0;
  const auto entity_ok = [&](std::size_t i) {
    for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"})
      if (s.compare(i, std::strlen(e), e) == 0) return true;
    return false;
  };
  for (std::size_t i = 0; i < s.size();) {
    if (s[i] == '&' && !entity_ok(i)) return "bad entity at " + std::to_string(i);
    if (s[i] != '<') {
      if (static_cast<unsigned char>(s[i]) < 0x20 && s[i] != '\n' && s[i] != '\t') return "control";
      ++i;
      continue;
    }
    if (s.compare(i, 2, "<?") == 0) {
      i = s.find("?>", i);
      if (i == std::string::npos) return "open <?";
      i += 2;
      continue;
    }
    const bool closing = s[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1);
    const std::size_t name_begin = j;
    while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '-')) ++j;
    const std::string name = s.substr(name_begin, j - name_begin);
    if (name.empty()) return "empty tag name at " + std::to_string(i);
    if (closing) {
      if (open.empty() || open.back() != name || s[j] != '>') return "unbalanced </" + name + ">";
      open.pop_back();
      i = j + 1;
      continue;
    }
    while (j < s.size() && s[j] != '>' && s[j] != '/') {
      while (s[j] == ' ') ++j;
      if (s[j] == '>' || s[j] == '/') break;
      const std::size_t eq = s.find('=', j);
      if (eq == std::string::npos || s[eq + 1] != '"') return "unquoted attribute in <" + name;
      const std::size_t close = s.find('"', eq + 2);
      if (close == std::string::npos) return "open attribute";
      for (std::size_t k = eq + 2; k < close; ++k)
        if (s[k] == '<' || (s[k] == '&' && !entity_ok(k))) return "raw < or & in attribute";
      j = close + 1;
    }
    if (open.empty() && ++roots > 1) return "two roots";
    if (s[j] == '/') {
      if (s[j + 1] != '>') return "bad />";
      i = j + 2;
    } else {
      open.push_back(name);
      i = j + 1;
    }
  }
  return open.empty() && roots == 1 ? "" : "unclosed <" + (open.empty() ? "" : open.back());
}

}  // namespace

TEST_CASE("a dot's total coverage is its area", "[render]") {
  Rasterizer raster;
  for (float r : {0.75f, 1.5f, 3.0f, 7.25f})
    for (Vec2f p : {Vec2f{30, 20}, Vec2f{30.3f, 20.71f}, Vec2f{31.93f, 22.5f}}) {
      const Moments m = AlphaMoments(raster.draw(OneDot(p, r)));
      INFO("r = " << r << " at " << p.x << ", " << p.y << ": coverage " << m.sum);
      CHECK(m.sum == Approx(kPi * r * r).epsilon(0.02));
    }
}

TEST_CASE("a dot at a subpixel offset is centred where it was placed", "[render]") {
  Rasterizer raster;
  for (float dx : {0.0f, 0.13f, 0.37f, 0.5f, 0.81f, 0.97f})
    for (float dy : {0.0f, 0.29f, 0.66f}) {
      const Vec2f p{30 + dx, 20 + dy};
      const Moments m = AlphaMoments(raster.draw(OneDot(p, 2.5f)));
      INFO("placed at " << p.x << ", " << p.y << ", centroid " << m.x << ", " << m.y);
      CHECK(std::abs(m.x - p.x) < 0.05);
      CHECK(std::abs(m.y - p.y) < 0.05);
    }
}

TEST_CASE("dots partly outside the frame are clipped, far ones and bad ones skipped", "[render]") {
  Rasterizer raster;
  // Centre 2 px left of the frame: only the segment beyond x = 0 remains.
  const float r = 3, d = 2;
  const double segment = r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d);
  CHECK(AlphaMoments(raster.draw(OneDot({-d, 20}, r))).sum == Approx(segment).epsilon(0.03));
  // A dot on the corner keeps a quarter; on the right edge half.
  CHECK(AlphaMoments(raster.draw(OneDot({64, 48}, 5))).sum == Approx(kPi * 25 / 4).epsilon(0.03));
  CHECK(AlphaMoments(raster.draw(OneDot({64, 20}, 5))).sum == Approx(kPi * 25 / 2).epsilon(0.03));

  DrawList list = Transparent(64, 48);
  DotBatch batch;
  const float nan = std::nanf(""), inf = INFINITY;
  for (Vec2f p : {Vec2f{-1e30f, 5}, Vec2f{5, 1e30f}, Vec2f{nan, 5}, Vec2f{inf, -inf},
                  Vec2f{-3.1f, -3.1f}, Vec2f{66.9f, 50.9f}, Vec2f{2e9f, 2e9f}})
    batch.dots.push_back({p, 3, {1, 1, 1, 1}});
  for (float bad_r : {0.0f, -1.0f, nan, inf, 1e9f})
    batch.dots.push_back({{-400, 9}, bad_r, {1, 1, 1, 1}});
  batch.outline = nan;
  list.items.push_back(batch);
  const Image& im = raster.draw(list);
  CHECK(AlphaMoments(im).sum == 0);  // every dot misses the frame (or is not a dot)
}

TEST_CASE("a rim adds a translucent ring centred on the dot's edge", "[render]") {
  Rasterizer raster;
  const float r = 4, w = 1.5f;
  // Fill alpha 1 inside r; the 0.6 rim over it changes no alpha there and adds 0.6 outside.
  const double expected = kPi * r * r + 0.6 * kPi * ((r + w / 2) * (r + w / 2) - r * r);
  const Image& im = raster.draw(OneDot({30.2f, 20.6f}, r, w));
  CHECK(AlphaMoments(im).sum == Approx(expected).epsilon(0.02));
  // At the dot's edge the white fill is darkened by the rim; the centre stays white.
  CHECK((im.pixel(30, 20) & 0xffffff) == 0xffffff);
  CHECK(((im.pixel(30 + 4, 20) >> 8) & 0xff) < 0xc0);
}

TEST_CASE("overlapping translucent dots keep pixels validly premultiplied", "[render]") {
  DrawList list = ManyDots(3000, 1, 7);
  list.width = 200;
  list.height = 120;
  list.background = {0, 0, 0, 0};
  for (Dot& d : std::get<DotBatch>(list.items[0]).dots) d.color.a = 0.4f;
  Rasterizer raster;
  const Image& im = raster.draw(list);
  bool valid = true;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const std::uint32_t v = im.pixel(x, y), a = v >> 24;
      valid &= ((v >> 16) & 0xff) <= a && ((v >> 8) & 0xff) <= a && (v & 0xff) <= a;
    }
  CHECK(valid);
}

TEST_CASE("drawing is deterministic and frames do not leak into each other", "[render]") {
  DrawList a = ManyDots(10000, 0.75f, 1), b = ManyDots(500, 0, 2);
  Text label;
  label.p = {960, 60};
  label.utf8 = "cosine-weighted: p(ω) = cos θ / π";
  label.size = 28;
  label.anchor = TextAnchor::Center;
  a.items.push_back(label);
  b.background = {1, 1, 1, 1};
  Rasterizer raster;
  const std::vector<std::uint8_t> first = raster.draw(a).pixels;
  raster.draw(b);
  CHECK(raster.draw(a).pixels == first);
  Rasterizer fresh;
  CHECK(fresh.draw(a).pixels == first);
}

TEST_CASE("text renders the seed's math glyphs, anchored on the advance", "[render]") {
  Rasterizer raster;
  const auto ink = [&](const std::string& s, TextAnchor anchor = TextAnchor::Left) {
    DrawList list = Transparent(200, 60);
    Text t;
    t.p = {100, 40};
    t.utf8 = s;
    t.size = 32;
    t.anchor = anchor;
    list.items.push_back(t);
    const Image& im = raster.draw(list);
    return std::make_pair(AlphaMoments(im), im.pixels);
  };
  // A glyph DejaVu lacks draws the .notdef box; each of these must draw something else.
  const auto missing = ink("\U0010FFFD").second;
  for (const char* glyph : {"ω", "θ", "√", "₁", "π", "α"}) {
    INFO("glyph " << glyph);
    const auto [m, pixels] = ink(glyph);
    CHECK(m.sum > 5);
    CHECK(pixels != missing);
  }
  CHECK(ink("E = mc²").second == ink("E = mc²").second);
  CHECK(ink("centred", TextAnchor::Center).first.x == Approx(100).margin(3));
  CHECK(ink("right", TextAnchor::Right).first.x < 100);
  CHECK(ink("left", TextAnchor::Left).first.x > 100);
  CHECK(ink("bad \xff\xfe utf-8 \x01").first.sum > 5);  // drawn, not a stuck Cairo context
}

TEST_CASE("CairoSolidArgb is the word Cairo paints for every channel and alpha byte", "[render]") {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(surface);
  cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
  int wrong = 0, unlike_premultiplied = 0;
  for (int a = 0; a < 256; ++a)
    for (int v = 0; v < 256; ++v) {
      // three channels, so each lands in every byte of the word once over the loop
      const Rgba c{v / 255.0f, (255 - v) / 255.0f, ((v * 7) % 256) / 255.0f, a / 255.0f};
      SetSourceColor(cr, c);
      cairo_paint(cr);
      cairo_surface_flush(surface);
      std::uint32_t painted;
      std::memcpy(&painted, cairo_image_surface_get_data(surface), 4);
      wrong += painted != CairoSolidArgb(c);
      unlike_premultiplied += painted != PremultipliedArgb(c);
    }
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  CHECK(wrong == 0);
  CHECK(unlike_premultiplied > 0);  // the case for a word of its own
}

namespace {

/// An opaque frame of random colours (premultiplied, as any opaque pixel is).
Image NoiseImage(int width, int height, std::uint32_t seed) {
  std::mt19937 rng(seed);
  Image image{
      width, height, 4 * width, std::vector<std::uint8_t>(std::size_t(4) * width * height), {}};
  for (std::size_t i = 0; i < image.pixels.size(); i += 4) {
    const std::uint32_t p = rng() | 0xff000000u;
    std::memcpy(&image.pixels[i], &p, 4);
  }
  return image;
}

/// t drawn over image by painter: by Cairo alone, or through its glyph runs onto the image.
void PaintText(TextPainter& painter, Image& image, const Text& t, bool blended) {
  cairo_surface_t* surface = cairo_image_surface_create_for_data(
      image.pixels.data(), CAIRO_FORMAT_ARGB32, image.width, image.height, image.stride);
  cairo_t* cr = cairo_create(surface);
  if (blended)
    painter.draw(cr, t, image);
  else
    painter.draw(cr, t);
  cairo_surface_flush(surface);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
}

}  // namespace

TEST_CASE("text blended from its glyphs' coverage has Cairo's pixels", "[render]") {
  // Glyphs whose images touch ("rn", "ff", "AV" at small sizes), math and bold, translucent and
  // opaque colours, runs across the frame's edges, each drawn three times by the same painter
  // (seen, made, kept) in three colours, over random pixels
  const char* strings[] = {"N = 10000   ⟨L_o⟩ = 1.0122   exact 1.0000",
                           "barycentric turn: fold-over",
                           "WAVAW rnrn ffi ||| .,;:",
                           "ω ∼ θ √ ₁ π α",
                           "n",
                           "   ",
                           "bad \xff\xfe utf-8"};
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0, 1);
  TextPainter blended, cairo;
  int cases = 0;
  for (const char* s : strings)
    for (int k = 0; k < 6; ++k) {
      Text t;
      t.utf8 = s;
      t.size = 9 + 31 * u(rng);
      t.bold = k % 2 == 1;
      t.anchor = k % 3 == 0   ? TextAnchor::Left
                 : k % 3 == 1 ? TextAnchor::Center
                              : TextAnchor::Right;
      t.p = {-40 + 400 * u(rng), -5 + 130 * u(rng)};
      Image ours = NoiseImage(320, 120, 3 + k), theirs = ours;
      for (int pass = 0; pass < 3; ++pass) {
        t.color = pass == 1 ? Rgba{0.93f, 0.94f, 0.96f, u(rng)}
                            : Rgba{u(rng), u(rng), u(rng), k % 2 ? 1.0f : u(rng)};
        PaintText(blended, ours, t, true);
        PaintText(cairo, theirs, t, false);
        INFO("'" << s << "' size " << t.size << " at " << t.p.x << ", " << t.p.y << " pass "
                 << pass);
        CHECK(ours.pixels == theirs.pixels);
        ++cases;
      }
    }
  CHECK(cases == 126);
  // Every run took our own way: a glyph's coverage, the layers of touching glyphs and Cairo's
  // one-mask way each matched Cairo's pixels when the run was made (else Cairo draws it)
  CHECK(blended.blended_runs() == 42);
}

TEST_CASE("a typeset label's formulas blended by our own code have Cairo's pixels", "[render]") {
  auto label = std::make_shared<TypesetLabel>();
  tex::Formula f;
  tex::Path loop;  // a curved, a straight and a thin stroke, in ems
  loop.move_to({0, -0.6});
  loop.cubic_to({0.5, -0.9}, {0.9, -0.1}, {0.4, 0.1});
  loop.line_to({0.05, 0.0});
  loop.close();
  tex::Path bar;
  bar.move_to({0.5, -0.31});
  bar.line_to({1.2, -0.31});
  bar.line_to({1.2, -0.28});
  bar.line_to({0.5, -0.28});
  bar.close();
  f.outlines = {loop, bar};
  f.advance = 1.3;
  label->formulas.push_back(f);
  label->runs.push_back({0, "p = ", nullptr});
  label->runs.push_back({1.4, "", &label->formulas[0]});
  label->runs.push_back({1.4 + kMathScale * 1.3, ",  weight", nullptr});
  label->advance = 5.5;
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(0, 1);
  TextPainter blended, cairo;
  for (int k = 0; k < 8; ++k) {
    Text t;
    t.utf8 = "p = $x$,  weight";
    t.typeset = label;
    t.size = 12 + 30 * u(rng);
    t.anchor = k % 2 ? TextAnchor::Center : TextAnchor::Left;
    t.p = {-30 + 300 * u(rng), 10 + 110 * u(rng)};
    t.color = {u(rng), u(rng), u(rng), k % 3 ? u(rng) : 1.0f};
    Image ours = NoiseImage(300, 130, 20 + k), theirs = ours;
    for (int pass = 0; pass < 2; ++pass) {  // its text runs seen, then made
      PaintText(blended, ours, t, true);
      PaintText(cairo, theirs, t, false);
      INFO("size " << t.size << " at " << t.p.x << ", " << t.p.y << " pass " << pass);
      CHECK(ours.pixels == theirs.pixels);
      CHECK(ours.pixels != NoiseImage(300, 130, 20 + k).pixels);
    }
  }
}

TEST_CASE("WritePng writes a PNG Cairo reads back, and fails loudly", "[render]") {
  const DrawList list = ManyDots(200, 0.5f, 3);
  Rasterizer raster;
  const Image& im = raster.draw(list);
  const std::string path =
      (std::filesystem::temp_directory_path() / "warpreel_test_render.png").string();
  WritePng(im, path);
  cairo_surface_t* back = cairo_image_surface_create_from_png(path.c_str());
  REQUIRE(cairo_surface_status(back) == CAIRO_STATUS_SUCCESS);
  CHECK(cairo_image_surface_get_width(back) == 1920);
  CHECK(cairo_image_surface_get_height(back) == 1080);
  // Opaque pixels survive the PNG round trip exactly.
  const unsigned char* data = cairo_image_surface_get_data(back);
  const int stride = cairo_image_surface_get_stride(back);
  bool same = true;
  for (int y = 0; y < 1080; ++y)
    same &= std::memcmp(data + std::size_t(y) * stride,
                        im.pixels.data() + std::size_t(y) * im.stride, 4 * 1920) == 0;
  CHECK(same);
  cairo_surface_destroy(back);
  std::filesystem::remove(path);
  CHECK_THROWS_WITH(WritePng(im, "/nonexistent-dir/x.png"),
                    Catch::Contains("/nonexistent-dir/x.png"));
}

TEST_CASE("the SVG has one circle per visible dot and parses as XML", "[render]") {
  DrawList list = ManyDots(10000, 0.75f, 4);
  const auto& dots = std::get<DotBatch>(list.items[0]).dots;
  const auto shown = std::count_if(dots.begin(), dots.end(), [&](const Dot& d) {
    const float e = d.radius + 0.375f;
    return d.p.x + e > 0 && d.p.x - e < 1920 && d.p.y + e > 0 && d.p.y - e < 1080;
  });
  list.items.push_back(Polyline{{{0, 0}, {10.5f, 3}, {20, 0}}, {1, 0, 0, 0.5f}, 1.5f, false, 4});
  list.items.push_back(Rect{{5, 5}, {1, 2}, {0, 0, 1, 1}});
  list.items.push_back(Text{{3, 4}, "a<b && \"c\" 'd' > e \x02 \xc3", 12, {1, 1, 1, 1}});
  const std::string svg = ToSvg(list);
  CHECK(XmlProblem(svg) == "");
  CHECK(Count(svg, "<circle") == std::size_t(shown));
  CHECK(svg.size() < 1000000);
  CHECK(svg.find(">a&lt;b &amp;&amp; &quot;c&quot; &apos;d&apos; &gt; e   \xef\xbf\xbd</text>") !=
        std::string::npos);
  CHECK(svg.find("<polyline points=\"0,0 10.5,3 20,0\" fill=\"none\" stroke=\"#ff0000\" "
                 "stroke-opacity=\"0.502\" stroke-width=\"1.5\" stroke-dasharray=\"4\"/>") !=
        std::string::npos);
  CHECK(svg.find("<rect x=\"1\" y=\"2\" width=\"4\" height=\"3\" fill=\"#0000ff\"/>") !=
        std::string::npos);
}

TEST_CASE("the SVG and the raster agree on a dot's place, size and colour", "[render]") {
  DrawList list = OneDot({12.5f, 7.25f}, 3);
  std::get<DotBatch>(list.items[0]).dots[0].color = {0.2f, 0.6f, 1.0f, 1};
  list.items.push_back(DotBatch{{{{40, 30}, 4, {1, 0, 0, 1}}, {{50, 30}, 4, {1, 0, 0, 1}}}});
  const std::string svg = ToSvg(list);
  CHECK(svg.find("<circle cx=\"12.5\" cy=\"7.25\" r=\"3\" fill=\"#3399ff\"/>") !=
        std::string::npos);
  CHECK(svg.find("<g fill=\"#ff0000\">\n<circle cx=\"40\" cy=\"30\" r=\"4\"/>") !=
        std::string::npos);
  Rasterizer raster;
  CHECK((raster.draw(list).pixel(12, 7) & 0xffffff) == 0x3399ff);
}

TEST_CASE("ValidUtf8 keeps valid text and replaces what XML or Cairo would reject", "[render]") {
  CHECK(ValidUtf8("ω θ √ ₁ 😀") == "ω θ √ ₁ 😀");
  CHECK(ValidUtf8("a\xc0\xaf"
                  "b") ==
        "a\xef\xbf\xbd\xef\xbf\xbd"
        "b");                                                                  // overlong '/'
  CHECK(ValidUtf8("\xed\xa0\x80") == "\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd");  // a surrogate
  CHECK(ValidUtf8("tab\there\n") == "tab here ");
  CHECK(ValidUtf8("\xe2\x82") == "\xef\xbf\xbd\xef\xbf\xbd");  // truncated
}

TEST_CASE("a sprite cache that starts over returns the same sprites", "[render]") {
  DotSprites tiny(1);  // over budget after every sprite
  for (int radius_q : {5, 48, 48, 131})
    for (int sx : {0, 7, 15}) {
      const DotSprite& s = tiny.get(radius_q, 12, sx, 15 - sx);
      const DotSprite fresh = MakeDotSprite(radius_q, 12, sx, 15 - sx);
      CHECK(s.bytes == fresh.bytes);
    }
  CHECK(tiny.bytes() < 200000);
}

TEST_CASE("caches sharing sprites across threads return MakeDotSprite's sprites", "[render]") {
  // Three threads asking for the same few hundred sprites in different orders, so that some
  // find a sprite another built and some wait for one being built (or, if its builder is slow,
  // build a copy of their own); then a budget that runs out
  const auto keys = [](int t) {
    std::mt19937 rng(t);
    std::vector<std::array<int, 4>> k;
    for (int i = 0; i < 600; ++i) {
      const int radius_q = 20 + int(rng() % 12), sx = int(rng() % 16), sy = int(rng() % 4);
      k.push_back({radius_q, i % 5 == 0 ? 0 : 10, sx, sy});
    }
    return k;
  };
  const auto run = [&](std::size_t budget) {
    auto shared = std::make_shared<SharedDotSprites>(budget);
    std::atomic<int> wrong{0}, from_shared{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 3; ++t)
      threads.emplace_back([&, t] {
        DotSprites own;
        own.share(shared);
        for (const auto& [radius_q, outline_q, sx, sy] : keys(t)) {
          const DotSprite& s = own.get(radius_q, outline_q, sx, sy);
          from_shared += &s == shared->slot(radius_q, outline_q, sx, sy);
          const DotSprite fresh = MakeDotSprite(radius_q, outline_q, sx, sy);
          wrong += s.bytes != fresh.bytes || s.has_ring != fresh.has_ring || s.size != fresh.size ||
                   s.pitch != fresh.pitch || s.reach != fresh.reach;
        }
      });
    for (std::thread& t : threads) t.join();
    CHECK(wrong == 0);
    // Every sprite asked for was built in the store once, by whichever thread asked first: a
    // cache sharing it now finds them all there
    DotSprites later;
    later.share(shared);
    int all_there = 0;
    for (int t = 0; t < 3; ++t)
      for (const auto& [radius_q, outline_q, sx, sy] : keys(t))
        all_there +=
            &later.get(radius_q, outline_q, sx, sy) == shared->slot(radius_q, outline_q, sx, sy);
    return std::tuple(from_shared.load(), all_there, shared->bytes());
  };
  const auto [from_store, all_there, bytes] = run(std::size_t(64) << 20);
  CHECK(from_store > 0);
  CHECK(all_there == 1800);
  CHECK(bytes > 0);
  const auto [some_shared, some_there, capped] = run(200000);  // room for a few shapes only
  CHECK(some_shared > 0);
  CHECK(some_there > 0);
  CHECK(some_there < 1800);
  CHECK(capped < 400000);
}

TEST_CASE("points sort back to front as std::sort of (depth, id) sorts them", "[render]") {
  std::mt19937_64 random(7);
  const auto check = [](const std::vector<double>& depths) {
    std::vector<std::uint64_t> keys;
    for (double d : depths) keys.push_back(KeyOfDepth(d));
    std::vector<int> expected(depths.size());
    std::iota(expected.begin(), expected.end(), 0);
    std::sort(expected.begin(), expected.end(),
              [&](int a, int b) { return depths[a] != depths[b] ? depths[a] < depths[b] : a < b; });
    std::vector<int> ids;
    SortByDepth(keys, ids);
    return ids == expected;
  };
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<double> spread, close, ties, huge;
  for (int i = 0; i < 5000; ++i) {
    spread.push_back(unit(random));
    // within a millionth of 0.3: the keys' high halves tie, their low halves do not
    close.push_back(0.3 + 1e-7 * unit(random));
    ties.push_back(std::round(unit(random) * 4) / 4);  // nine depths, many points each
    huge.push_back(unit(random) * 1e300);
  }
  ties.push_back(-0.0), ties.push_back(0.0), ties.push_back(-0.0);
  huge.push_back(std::numeric_limits<double>::infinity());
  huge.push_back(-std::numeric_limits<double>::infinity());
  CHECK(check(spread));
  CHECK(check(close));
  CHECK(check(ties));
  CHECK(check(huge));
  CHECK(check(std::vector<double>(3000, 0.5)));
  CHECK(check({}));
  CHECK(check({2.0}));
}

TEST_CASE("dot sprites built eight columns at a time are the portable loop's to the byte",
          "[render]") {
  // Radii from a sixteenth of a pixel to kMaxDotRadius, without a rim and with thin to wide ones,
  // at subpixel offsets from the corner to the far edge: all of a sprite's rows and columns
  int compared = 0;
  for (int radius_q = 1; radius_q <= int(kMaxDotRadius) * kDotSubpixels;
       radius_q = radius_q < 40 ? radius_q + 3 : radius_q * 2)
    for (int outline_q : {0, 11, 19, 40})
      for (auto [sx, sy] : {std::pair{0, 0}, {7, 3}, {15, 15}, {8, 12}}) {
        INFO("radius_q " << radius_q << ", outline_q " << outline_q << ", offset " << sx << ","
                         << sy);
        const DotSprite fast = MakeDotSprite(radius_q, outline_q, sx, sy);
        const DotSprite portable = MakeDotSprite(radius_q, outline_q, sx, sy, /*portable=*/true);
        REQUIRE(fast.size == portable.size);
        CHECK(fast.bytes == portable.bytes);
        ++compared;
      }
  CHECK(compared > 250);
}

#if defined(__x86_64__)
/// How many of the products of two bytes avx512::Div255 divides otherwise than Div255.
WARPREEL_AVX512 int Div255Differences() {
  int differ = 0;
  for (int x0 = 0; x0 <= 255 * 255; x0 += 32) {
    alignas(64) std::uint16_t x[32], q[32];
    for (int i = 0; i < 32; ++i) x[i] = std::uint16_t(std::min(x0 + i, 255 * 255));
    _mm512_store_si512(q, avx512::Div255(_mm512_load_si512(x)));
    for (int i = 0; i < 32; ++i) differ += q[i] != Div255(x[i]);
  }
  return differ;
}

TEST_CASE("the SIMD Div255, a multiply-high, is Div255 for every product of two bytes",
          "[render]") {
  if (!cpu::HasAvx512()) return;  // nothing to compare on this CPU
  CHECK(Div255Differences() == 0);
}
#endif

TEST_CASE("the AVX-512, the AVX2 and the portable dot blend give the same pixels", "[render]") {
  // Random dots of many radii and subpixel offsets, rimmed, some across the edges; radii whose
  // sprites are 4, 8, 12... pixels wide, so the AVX-512 rows end on a full and on a half step;
  // rims black (the default), white (highlighted dots') and coloured
  for (const Rgba rim : {Rgba{0, 0, 0, 0.6f}, Rgba{1, 1, 1, 0.95f}, Rgba{0.3f, 0.6f, 0.9f, 0.7f},
                         Rgba{1, 0, 1, 1}}) {
    INFO("rim " << rim.r << " " << rim.g << " " << rim.b << " " << rim.a);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0, 1);
    DotBatch batch;
    batch.outline = 0.9f;
    batch.outline_color = rim;
    for (int i = 0; i < 3000; ++i)  // half of them opaque, which the SIMD blends treat apart
      batch.dots.push_back({Vec2f(u(rng) * 220 - 10, u(rng) * 140 - 10), 0.5f + 9 * u(rng),
                            Rgba{u(rng), u(rng), u(rng), i % 2 ? 1 : 0.2f + 0.8f * u(rng)}});
    Image fast = GreyImage(200, 120);
    Image avx2 = fast, portable = fast;
    DotSprites sprites;
    BlitDots(batch, fast, sprites);
    BlitDots(batch, avx2, sprites, BlitPath::Avx2);
    BlitDots(batch, portable, sprites, BlitPath::Portable);
    CHECK(fast.pixels != std::vector<std::uint8_t>(fast.pixels.size(), 0));
    CHECK(fast.pixels == portable.pixels);
    CHECK(avx2.pixels == portable.pixels);
  }
}

TEST_CASE("ColorsOfDensity is ColorOfDensity", "[render]") {
  const auto same = [](const Rgba& a, const Rgba& b) {
    return std::memcmp(&a, &b, sizeof(Rgba)) == 0;
  };
  const auto red = [](double relative) { return ColorOfDensity(relative).r; };
  // Densities with no colour, the ends of the scale (1/4, 4) and past them, and random ones
  std::vector<double> relative = {0.0,    -0.0,   -1.0,  std::nan(""), INFINITY, -INFINITY,
                                  1e-310, 1e-300, 1e300, 0.25,         4.0,      1.0,
                                  0.2,    5.0,    0.5,   2.0};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> exponent(-2.5, 2.5);
  for (int i = 0; i < 1 << 20; ++i) relative.push_back(std::exp2(exponent(rng)));
  // Red leaves the gamut at both ends of the scale: where it crosses 0 (clamped) and the sRGB
  // curve's knee (its linear part below, its power above), the vector path must fall back to the
  // scalar one. Each crossing is found by bisection to adjacent doubles, with 64 on each side.
  const auto crossing = [&](double a, double b, auto above) {
    for (int k = 0; k < 200 && std::nextafter(a, b) != b; ++k) {
      const double mid = a + (b - a) / 2;
      (above(mid) == above(a) ? a : b) = mid;
    }
    double x = a;
    for (int k = 0; k < 64; ++k) x = std::nextafter(x, 0.0);
    for (int k = 0; k < 129; ++k, x = std::nextafter(x, INFINITY)) relative.push_back(x);
  };
  int crossings = 0;
  const auto scan = [&](auto above) {
    double previous = std::exp2(-2.2);
    for (int k = 1; k <= 4096; ++k) {
      const double next = std::exp2(-2.2 + 4.4 * k / 4096);
      if (above(previous) != above(next)) crossing(previous, next, above), ++crossings;
      previous = next;
    }
  };
  scan([&](double r) { return red(r) > 0; });
  // the linear part ends at 12.92 * 0.0031308 = 0.0404499..., the power starts at 0.040441...
  scan([&](double r) { return red(r) >= 0.040445f; });
  CHECK(crossings == 2);  // red leaves the gamut below 0 at one end of the scale only
  // Every length, so that the vectors' tails and the blocks' ends come out too
  for (const std::size_t count : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(9),
                                  std::size_t(257), relative.size()}) {
    std::vector<Rgba> fast(count);
    ColorsOfDensity(relative.data(), count, fast.data());
    int wrong = 0;
    for (std::size_t i = 0; i < count; ++i) wrong += !same(fast[i], ColorOfDensity(relative[i]));
    INFO(count << " densities");
    CHECK(wrong == 0);
  }
}

TEST_CASE("PremultipliedArgbFast is PremultipliedArgb", "[render]") {
  // Out of range, NaN, infinities, signed zeros, the floats around each half step of 255 c,
  // and random colours
  std::vector<float> special = {0.0f,   -0.0f,  1.0f,          -1.0f,    2.0f,      1e30f,
                                -1e30f, 1e-30f, std::nanf(""), INFINITY, -INFINITY, 0.99999994f};
  for (int k = 0; k < 255; ++k) {
    const float half = (k + 0.5f) / 255.0f;
    special.push_back(half);
    special.push_back(std::nextafter(half, 0.0f));
    special.push_back(std::nextafter(half, 1.0f));
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.1f, 1.1f);
  int differ = 0, n = 0;
  for (int i = 0; i < 200000; ++i) {
    const auto pick = [&](int k) {
      return (i + k) % 3 == 0 ? special[rng() % special.size()] : u(rng);
    };
    const Rgba c{pick(0), pick(1), pick(2), i % 5 == 0 ? 1.0f : pick(3)};
    differ += PremultipliedArgbFast(c) != PremultipliedArgb(c);
    ++n;
  }
  CHECK(n == 200000);
  CHECK(differ == 0);

  // The blitter's batch of them (four dots at a time with AVX-512, a tail of one to three)
  for (const std::size_t count : {std::size_t(0), std::size_t(3), std::size_t(4097)}) {
    std::vector<Dot> dots(count);
    for (std::size_t i = 0; i < count; ++i) {
      const auto pick = [&](int k) {
        return (i + k) % 3 == 0 ? special[rng() % special.size()] : u(rng);
      };
      dots[i].color = {pick(0), pick(1), pick(2), i % 5 == 0 ? 1.0f : pick(3)};
    }
    std::vector<std::uint32_t> fast, portable;
    ArgbOfDots(dots, fast);
    ArgbOfDots(dots, portable, BlitPath::Portable);
    REQUIRE(fast.size() == count);
    REQUIRE(portable.size() == count);
    int wrong = 0;
    for (std::size_t i = 0; i < count; ++i)
      wrong += fast[i] != PremultipliedArgb(dots[i].color) || portable[i] != fast[i];
    CHECK(wrong == 0);
  }
}

TEST_CASE("RoundNearest rounds as std::lround", "[render]") {
  // Halves away from zero, the float just below a half, and random floats up to 1e9
  for (float v : {0.0f, -0.0f, 0.5f, 1.5f, 2.5f, -0.5f, -2.5f, 0.49999997f, -0.49999997f,
                  8388607.5f, -8388607.5f, 1e9f, -1e9f})
    CHECK(RoundNearest(v) == std::lround(v));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  int differ = 0;
  for (int i = 0; i < 1000000; ++i) {
    const float v = u(rng) * std::pow(10.0f, float(i % 10));
    differ += RoundNearest(v) != std::lround(v);
  }
  CHECK(differ == 0);
}

TEST_CASE("lines drawn through coverage masks match Cairo's own stroke", "[render]") {
  // A circle outline, a dashed zigzag with sharp miters, a line leaving the frame, and a long
  // diagonal whose box is too large for a mask (Cairo draws it directly)
  std::vector<Polyline> lines;
  Polyline circle;
  for (int i = 0; i < 128; ++i)
    circle.points.push_back({float(160 + 90 * std::cos(2 * kPi * i / 128)),
                             float(100 + 90 * std::sin(2 * kPi * i / 128))});
  circle.closed = true;
  circle.width = 1.6f;
  circle.color = {0.58f, 0.62f, 0.7f, 0.55f};
  lines.push_back(circle);
  Polyline zigzag{{{20, 20}, {60, 24}, {30, 40}, {90, 44}}, {1, 0.8f, 0.2f, 1}, 3.5f, false, 5};
  lines.push_back(zigzag);
  lines.push_back(Polyline{{{300, 10}, {340, 190}}, {0.2f, 0.9f, 1, 0.8f}, 2});
  lines.push_back(Polyline{{{0, 0}, {1919, 1079}}, {1, 1, 1, 0.5f}, 1.2f});
  for (Polyline line : lines) {
    line.still = true;
    DrawList list;
    list.width = 1920;
    list.height = 1080;
    list.items.push_back(line);
    Rasterizer raster;
    const Image& ours = raster.draw(list);
    const Image theirs = CairoDrawn(ours, line);
    int worst = 0, inked = 0;
    for (std::size_t i = 0; i < ours.pixels.size(); i += 4) {
      std::uint32_t p;
      std::memcpy(&p, &ours.pixels[i], 4);
      inked += p != ours.damage.background;
      for (int k = 0; k < 4; ++k)
        worst = std::max(worst, std::abs(int(ours.pixels[i + k]) - int(theirs.pixels[i + k])));
    }
    CHECK(inked > 50);
    CHECK(worst <= 1);
  }
}

TEST_CASE("the AVX-512 and the portable mask blend give the same pixels and damage", "[render]") {
  // Circles and zigzags of many widths (runs of every length, so every tail of the eight-pixel
  // steps), opaque and translucent, some across the frame's edges, over random pixels
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  Image fast{300, 200, 1200, std::vector<std::uint8_t>(1200 * 200), {}};
  for (std::size_t i = 0; i < fast.pixels.size(); i += 4) {
    const auto grey = static_cast<std::uint8_t>(rng() % 256);
    fast.pixels[i] = fast.pixels[i + 1] = fast.pixels[i + 2] = grey, fast.pixels[i + 3] = 255;
  }
  fast.damage.reset(300, 200, 0);
  Image portable = fast;
  StrokeMasks masks, portable_masks;
  for (int i = 0; i < 24; ++i) {
    Polyline line;
    const float cx = 320 * u(rng) - 10, cy = 220 * u(rng) - 10, r = 5 + 80 * u(rng);
    const int n = i % 3 == 0 ? 4 : 48;
    for (int k = 0; k < n; ++k)
      line.points.push_back({cx + r * std::cos(6.2831853f * k / n + (i % 3 == 0 ? 0 : u(rng))),
                             cy + r * std::sin(6.2831853f * k / n)});
    line.closed = i % 2 == 0;
    line.width = 0.6f + 9 * u(rng);
    line.color = {u(rng), u(rng), u(rng), i % 4 == 1 ? 1 : 0.1f + 0.9f * u(rng)};
    line.still = true;
    CHECK(masks.draw(line, fast));
    CHECK(portable_masks.draw(line, portable, /*portable=*/true));
  }
  // Into the bottom-right corner: runs that end within a step of the end of the pixels
  Polyline corner;
  corner.points = {{240, 199.5f}, {299.5f, 199.5f}, {299.5f, 140}};
  corner.width = 3, corner.color = {0.2f, 0.8f, 0.4f, 0.6f}, corner.still = true;
  const std::uint32_t before = fast.pixel(299, 199);
  CHECK(masks.draw(corner, fast));
  CHECK(portable_masks.draw(corner, portable, /*portable=*/true));
  CHECK(fast.pixel(299, 199) != before);
  CHECK(fast.pixels == portable.pixels);
  CHECK(fast.damage.tiles == portable.damage.tiles);
  int touched = 0, undamaged = 0, clean = 0;  // every pixel drawn on lies in a damaged tile
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 300; ++x) {
      const std::size_t at = std::size_t(y) * 1200 + 4 * x;
      const bool grey = fast.pixels[at] == fast.pixels[at + 1] &&
                        fast.pixels[at + 1] == fast.pixels[at + 2] && fast.pixels[at + 3] == 255;
      const bool dirty = fast.damage.dirty(x / Damage::kTileWidth, y / Damage::kTileHeight);
      touched += !grey, undamaged += !grey && !dirty, clean += !dirty;
    }
  CHECK(touched > 1000);
  CHECK(undamaged == 0);
  CHECK(clean > 0);

  // A circle alone leaves the tiles of its middle clean, not its whole box
  Image one{300, 200, 1200, std::vector<std::uint8_t>(1200 * 200), {}};
  one.damage.reset(300, 200, 0);
  Polyline circle;
  for (int k = 0; k < 64; ++k)
    circle.points.push_back(
        {150 + 80 * std::cos(6.2831853f * k / 64), 100 + 80 * std::sin(6.2831853f * k / 64)});
  circle.closed = true, circle.width = 1.5f, circle.color = {1, 1, 1, 1}, circle.still = true;
  StrokeMasks alone;
  CHECK(alone.draw(circle, one));
  CHECK(one.damage.dirty(230 / Damage::kTileWidth, 100 / Damage::kTileHeight));
  CHECK_FALSE(one.damage.dirty(150 / Damage::kTileWidth, 100 / Damage::kTileHeight));
  CHECK_FALSE(one.damage.dirty(75 / Damage::kTileWidth, 24 / Damage::kTileHeight));  // a corner
}

TEST_CASE("BlendConstant is BlendCoverage of a run of one coverage byte", "[render]") {
  // Every coverage byte, runs of 1 to 40 pixels, opaque and translucent colours, over random
  // pixels (the fills' vector runs are held to this by the fill test below)
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0, 1);
  constexpr int kPixels = 64;
  std::vector<std::uint8_t> under(4 * kPixels);
  for (std::uint8_t& byte : under) byte = static_cast<std::uint8_t>(rng() % 256);
  int wrong = 0, runs = 0;
  for (int coverage = 0; coverage < 256; ++coverage) {
    const Rgba color{u(rng), u(rng), u(rng), coverage % 3 == 0 ? 1.0f : u(rng)};
    const std::uint32_t argb = PremultipliedArgb(color);
    const int n = 1 + coverage % 40;
    const int at = int(rng() % (kPixels - n + 1));
    std::vector<std::uint8_t> constant = under, expected = under;
    const std::vector<std::uint8_t> cover(n, static_cast<std::uint8_t>(coverage));
    BlendConstant(constant.data() + 4 * at, n, static_cast<std::uint8_t>(coverage), argb);
    BlendCoverage(expected.data() + 4 * at, cover.data(), n, argb,
                  expected.data() + expected.size(), /*portable=*/true);
    wrong += constant != expected;
    runs += expected != under || coverage == 0;
  }
  CHECK(wrong == 0);
  CHECK(runs >
        250);  // (a run at a low coverage of a dark colour may leave its pixels as they were)
}

TEST_CASE("the line raster's AVX-512 and portable rows give the same pixels", "[render]") {
  // Random polylines of short and long pieces, steep and shallow, thin and wide, dashed or not,
  // open and closed, some leaving the frame; rows of 1 to 16 and more pixels
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  Image fast = GreyImage(300, 200);
  const Image background = fast;
  Image portable = fast;
  LineRaster a, b;
  for (int i = 0; i < 200; ++i) {
    Polyline line;
    line.width = 0.3f + 6 * u(rng);
    line.color = {u(rng), u(rng), u(rng), 0.2f + 0.8f * u(rng)};
    line.closed = i % 3 == 0;
    line.dash = i % 4 == 0 ? 1 + 6 * u(rng) : 0;
    Vec2f p(u(rng) * 340 - 20, u(rng) * 240 - 20);
    const float step = i % 2 ? 2 + 6 * u(rng) : 10 + 120 * u(rng);
    for (int k = 0; k < 2 + i % 9; ++k) {
      line.points.push_back(p);
      const float angle = 2 * kPi * u(rng);
      p += step * Vec2f(std::cos(angle), std::sin(angle));
    }
    a.draw(line, fast);
    b.draw(line, portable, true);
  }
  // Steep pieces of closed zigzags (rounded at both ends: the AVX-512 path covers each over its
  // box of up to 16 columns, the portable one row by row)
  for (int i = 0; i < 60; ++i) {
    Polyline line;
    line.width = 0.4f + 5 * u(rng);
    line.color = {u(rng), u(rng), u(rng), 0.3f + 0.7f * u(rng)};
    line.closed = true;
    Vec2f p(u(rng) * 320 - 10, u(rng) * 220 - 10);
    for (int k = 0; k < 6; ++k) {
      line.points.push_back(p);
      p += Vec2f((u(rng) - 0.5f) * (4 + 16 * u(rng)), (k % 2 ? -1 : 1) * (8 + 60 * u(rng)));
    }
    a.draw(line, fast);
    b.draw(line, portable, true);
  }
  // Along the last rows into the bottom-right corner: runs that end within a step of the end of
  // the pixels and of the coverage (the AVX-512 loops read ahead only where that lies before it)
  for (const float width : {1.0f, 2.5f, 6.0f}) {
    Polyline edge;
    edge.width = width;
    edge.color = {0.9f, 0.3f, 0.2f, 0.7f};
    edge.points = {{250, 199.5f}, {299.5f, 199.5f}, {299.5f, 150}};
    a.draw(edge, fast);
    b.draw(edge, portable, true);
    // and in pieces of 1-7 px (each covered over its box, two rows a step)
    Polyline steps = edge;
    steps.points.clear();
    for (int k = 0; k < 40; ++k)
      steps.points.push_back({299.5f - 1.3f * k * (1 + k % 5), 196 + 4 * std::sin(0.7f * k)});
    a.draw(steps, fast);
    b.draw(steps, portable, true);
  }
  CHECK(fast.pixel(299, 199) != background.pixel(299, 199));
  CHECK(fast.pixels != background.pixels);
  CHECK(fast.pixels == portable.pixels);
}

TEST_CASE("the fill's AVX-512 and portable rows give the same pixels and damage", "[render]") {
  // Random shapes, convex and not, of 3 to 40 points, opaque and translucent, small and large,
  // some across the frame's edges, some into its bottom-right corner (runs and edge cells that
  // end within a step of the end of the pixels), over a frame of random greys
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0, 1);
  Image fast{301, 203, 4 * 301, std::vector<std::uint8_t>(std::size_t(4) * 301 * 203), {}};
  for (std::size_t i = 0; i < fast.pixels.size(); i += 4) {
    const auto grey = static_cast<std::uint8_t>(rng() % 256);
    fast.pixels[i] = fast.pixels[i + 1] = fast.pixels[i + 2] = grey, fast.pixels[i + 3] = 255;
  }
  fast.damage.reset(301, 203, 0);
  const Image background = fast;
  Image portable = fast;
  LineRaster a, b;
  for (int i = 0; i < 120; ++i) {
    Polyline shape;
    const bool corner = i % 10 == 0;
    const Vec2f centre = corner ? Vec2f(296, 199) : Vec2f(340 * u(rng) - 20, 240 * u(rng) - 20);
    const float size = i % 3 == 0 ? 2 + 6 * u(rng) : 10 + 90 * u(rng);
    const int n = 3 + int(rng() % 38);
    for (int k = 0; k < n; ++k) {
      const float angle = 2 * kPi * (k + 0.8f * u(rng)) / n;
      const float r = size * (i % 4 == 1 ? 0.3f + 0.7f * u(rng) : 1.0f);
      shape.points.push_back(centre + r * Vec2f(std::cos(angle), std::sin(angle)));
    }
    shape.width = 0, shape.closed = true;
    shape.fill = {u(rng), u(rng), u(rng), i % 5 == 0 ? 1.0f : 0.1f + 0.9f * u(rng)};
    CHECK(a.fill(shape, fast));
    CHECK(b.fill(shape, portable, /*portable=*/true));
  }
  CHECK(fast.pixel(300, 202) != background.pixel(300, 202));
  CHECK(fast.pixels != background.pixels);
  CHECK(fast.pixels == portable.pixels);
  CHECK(fast.damage.tiles == portable.damage.tiles);
}

TEST_CASE("shapes filled by the raster keep the area and edges of Cairo's fill", "[render]") {
  // A warped grid's shaded cell (24 points, curved edges), a thin sliver, a concave star, a shape
  // across the frame's left and bottom edges, one wider than the frame, a tiny one inside a pixel
  std::vector<Polyline> shapes;
  const auto shape_of = [](std::vector<Vec2f> points) {
    Polyline shape;
    shape.points = std::move(points);
    return shape;
  };
  Polyline cell;
  for (int e = 0; e < 4; ++e)
    for (int k = 0; k < 6; ++k) {
      const float t = k / 6.0f;
      const Vec2f corners[5] = {{100, 100}, {160, 96}, {170, 150}, {95, 160}, {100, 100}};
      const Vec2f p = corners[e] + (corners[e + 1] - corners[e]) * t;
      cell.points.push_back(p + Vec2f(4 * std::sin(p.y / 9), 3 * std::cos(p.x / 11)));
    }
  shapes.push_back(cell);
  shapes.push_back(shape_of({{200, 20}, {420, 31.5f}, {200, 22.3f}}));
  Polyline star;
  for (int i = 0; i < 10; ++i)
    star.points.push_back(Vec2f(300, 150) + (i % 2 ? 30.0f : 80.0f) * Vec2f(std::cos(kPi * i / 5),
                                                                            std::sin(kPi * i / 5)));
  shapes.push_back(star);
  shapes.push_back(shape_of({{-40.3f, 180}, {60, 170.2f}, {80.7f, 260}, {-10, 230}}));
  shapes.push_back(shape_of({{-100, 40}, {600, 60.5f}, {580, 90}, {-90, 80}}));
  shapes.push_back(shape_of({{250.2f, 230.1f}, {250.8f, 230.3f}, {250.4f, 230.9f}}));
  for (Polyline& shape : shapes) {
    shape.width = 0, shape.closed = true;
    shape.fill = {0.9f, 0.6f, 0.3f, 0.45f};
    DrawList list;
    list.width = 480;
    list.height = 250;
    list.items.push_back(shape);
    Rasterizer raster;
    const Image ours = raster.draw(list);
    const Image theirs = CairoDrawn(ours, shape, /*fill=*/true);
    const int background = ours.pixels[1];
    double ink_ours = 0, ink_theirs = 0;
    int worst = 0;
    for (std::size_t i = 0; i < ours.pixels.size(); ++i) {
      if (i % 4 == 1)
        ink_ours += ours.pixels[i] - background, ink_theirs += theirs.pixels[i] - background;
      worst = std::max(worst, std::abs(int(ours.pixels[i]) - int(theirs.pixels[i])));
    }
    INFO("shape of " << shape.points.size() << " points starting at " << shape.points[0].x << ", "
                     << shape.points[0].y << ": ink " << ink_ours << " against Cairo's "
                     << ink_theirs << ", worst channel " << worst);
    CHECK(ink_theirs > 10);
    CHECK(std::abs(ink_ours - ink_theirs) <= 0.01 * ink_theirs + 2);
    // Cairo samples a pixel on a grid, ours is its exact area: a few levels apart at the edges
    CHECK(worst <= 8);
    // The tiles it marked are the ones the next frame clears: nothing of it stays behind
    list.items.clear();
    const Image& next = raster.draw(list);
    int left_behind = 0;
    for (std::size_t i = 0; i < next.pixels.size(); i += 4)
      left_behind += std::memcmp(&next.pixels[i], &next.damage.background, 4) != 0;
    CHECK(left_behind == 0);
  }
}

TEST_CASE("a fill reaching far past the frame covers the frame's part of it, exactly", "[render]") {
  // A band 10 px wide whose ends lie 1e30 px above and below the frame: no int holds them
  Polyline band;
  band.points = {{10, -1e30f}, {20, -1e30f}, {20, 1e30f}, {10, 1e30f}};
  band.width = 0, band.closed = true, band.fill = {1, 1, 1, 1};
  DrawList list;
  list.width = 40, list.height = 30;
  list.items.push_back(band);
  Rasterizer raster;
  const Image& image = raster.draw(list);
  int wrong = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint32_t white = 0xffffffffu, p = image.pixel(x, y);
      wrong += (x >= 10 && x < 20) ? p != white : p != image.damage.background;
    }
  CHECK(wrong == 0);
}

TEST_CASE("moving lines keep the ink and place of Cairo's stroke", "[render]") {
  // What the line raster draws instead of Cairo for a line that moves: a 3D outline's circle, a
  // dashed parallel, a warped grid's thin line of short segments, a steep and a shallow line,
  // one leaving the frame; each against Cairo's own stroke on the same background
  std::vector<Polyline> lines;
  Polyline circle;
  for (int i = 0; i < 128; ++i)
    circle.points.push_back({float(400 + 300 * std::cos(2 * kPi * i / 128)),
                             float(250 + 200 * std::sin(2 * kPi * i / 128))});
  circle.closed = true;
  circle.width = 1.6f;
  circle.color = {0.62f, 0.66f, 0.74f, 0.55f};
  lines.push_back(circle);
  Polyline dashed = circle;
  dashed.width = 1.12f, dashed.dash = 5, dashed.color.a = 0.3f;
  for (Vec2f& p : dashed.points) p = 0.6f * p + Vec2f(100, 60);
  lines.push_back(dashed);
  Polyline grid;
  for (int i = 0; i <= 96; ++i)
    grid.points.push_back({float(60 + 6 * i), float(420 - 40 * std::sin(i / 30.0))});
  grid.width = 1, grid.color = {0.62f, 0.66f, 0.74f, 0.3f};
  lines.push_back(grid);
  lines.push_back(Polyline{{{700, 20}, {730, 470}}, {1, 1, 1, 1}, 1.6f});
  lines.push_back(Polyline{{{20, 30}, {780, 52}}, {0.2f, 0.9f, 1, 0.8f}, 2.5f});
  lines.push_back(Polyline{{{600, 300}, {900, 420}}, {1, 0.8f, 0.2f, 1}, 1.6f});
  for (const Polyline& line : lines) {
    REQUIRE(!line.still);
    DrawList list;
    list.width = 800;
    list.height = 500;
    list.items.push_back(line);
    Rasterizer raster;
    const Image& ours = raster.draw(list);
    const Image theirs = CairoDrawn(ours, line);
    // Ink: how far each pixel's green moved from the background's, summed; and the worst pixel
    const int background = ours.pixels[1];
    double ink_ours = 0, ink_theirs = 0;
    int worst = 0;
    for (std::size_t i = 1; i < ours.pixels.size(); i += 4) {
      ink_ours += ours.pixels[i] - background;
      ink_theirs += theirs.pixels[i] - background;
      worst = std::max(worst, std::abs(int(ours.pixels[i]) - int(theirs.pixels[i])));
    }
    INFO("points " << line.points.size() << ", width " << line.width << ", dash " << line.dash
                   << ": ink " << ink_ours << " against Cairo's " << ink_theirs << ", worst pixel "
                   << worst);
    CHECK(ink_theirs > 1000);
    CHECK(std::abs(ink_ours - ink_theirs) <= 0.04 * ink_theirs);
    // the same pixels to within 40% of the line's full strength: the same place, width and dashes
    CHECK(worst <= 0.4 * std::abs(ColorByte(line.color.g) - background) * line.color.a + 2);
  }
}
