// Our RGB -> Y'CbCr conversion against swscale's exact-rounding bilinear path at the same matrix,
// range and chroma siting: the two agree within one code value on pictures with flat areas,
// gradients, noise and sharp edges (dots on a dark background, as our frames are).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

extern "C" {
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "encode/yuv.h"
#include "math/rng.h"

using namespace warpreel;

namespace {

struct Picture {
  int width, height;
  std::vector<std::uint32_t> argb;
};

Picture TestPicture(int width, int height) {
  Picture pic{width, height, std::vector<std::uint32_t>(static_cast<std::size_t>(width) * height)};
  Pcg32 rng(7);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint32_t r, g, b;
      if (x < width / 3) {  // gradients
        r = 255 * x / width, g = 255 * y / height, b = 255 - 255 * (x + y) / (width + height);
      } else if (x < 2 * width / 3) {  // noise
        r = rng.NextU32() & 255, g = rng.NextU32() & 255, b = rng.NextU32() & 255;
      } else {  // hard-edged dots on the dark background, and pure white and black
        bool dot = ((x / 5) + (y / 3)) % 4 == 0;
        r = dot ? 250 : 18, g = dot ? 40 : 20, b = dot ? 200 : 26;
        if (y < 4) r = g = b = y % 2 ? 255 : 0;
      }
      pic.argb[static_cast<std::size_t>(y) * width + x] = 0xff000000u | r << 16 | g << 8 | b;
    }
  return pic;
}

struct Planes {
  std::vector<std::uint8_t> y, u, v;
  YuvPlanes view;
  Planes(int w, int h, int cw, int ch) : y(w * h), u(cw * ch), v(cw * ch) {
    view.data[0] = y.data(), view.data[1] = u.data(), view.data[2] = v.data();
    view.linesize[0] = w, view.linesize[1] = view.linesize[2] = cw;
  }
};

Planes Swscale(const Picture& pic, AVPixelFormat format) {
  bool sub = format == AV_PIX_FMT_YUV420P;
  Planes out(pic.width, pic.height, sub ? pic.width / 2 : pic.width,
             sub ? pic.height / 2 : pic.height);
  SwsContext* s = sws_alloc_context();
  av_opt_set_int(s, "srcw", pic.width, 0);
  av_opt_set_int(s, "srch", pic.height, 0);
  av_opt_set_int(s, "src_format", AV_PIX_FMT_RGB32, 0);
  av_opt_set_int(s, "dstw", pic.width, 0);
  av_opt_set_int(s, "dsth", pic.height, 0);
  av_opt_set_int(s, "dst_format", format, 0);
  av_opt_set_int(s, "sws_flags",
                 SWS_BILINEAR | SWS_ACCURATE_RND | SWS_BITEXACT | SWS_FULL_CHR_H_INP, 0);
  if (sub) {
    av_opt_set_int(s, "dst_h_chr_pos", 0, 0);
    av_opt_set_int(s, "dst_v_chr_pos", 128, 0);
  }
  REQUIRE(sws_init_context(s, nullptr, nullptr) >= 0);
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  sws_setColorspaceDetails(s, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
  const std::uint8_t* src[] = {reinterpret_cast<const std::uint8_t*>(pic.argb.data())};
  const int stride[] = {4 * pic.width};
  sws_scale(s, src, stride, 0, pic.height, out.view.data, out.view.linesize);
  sws_freeContext(s);
  return out;
}

int MaxDifference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

}  // namespace

TEST_CASE("4:2:0 conversion agrees with swscale within one code value", "[encode][yuv]") {
  // (Below about 16 rows swscale's own filter positions drift from the siting at the edges.)
  for (auto [w, h] :
       {std::pair{96, 64}, std::pair{1920, 1080}, std::pair{34, 20}, std::pair{854, 480}}) {
    INFO(w << "x" << h);
    Picture pic = TestPicture(w, h);
    Planes ours(w, h, w / 2, h / 2);
    std::vector<std::uint32_t> scratch;
    ArgbToYuv420(reinterpret_cast<const std::uint8_t*>(pic.argb.data()), 4 * w, w, h, ours.view,
                 scratch);
    Planes reference = Swscale(pic, AV_PIX_FMT_YUV420P);
    CHECK(MaxDifference(ours.y, reference.y) <= 1);
    CHECK(MaxDifference(ours.u, reference.u) <= 1);
    CHECK(MaxDifference(ours.v, reference.v) <= 1);
  }
}

TEST_CASE("4:4:4 conversion agrees with swscale within one code value", "[encode][yuv]") {
  Picture pic = TestPicture(90, 33);
  Planes ours(90, 33, 90, 33);
  ArgbToYuv444(reinterpret_cast<const std::uint8_t*>(pic.argb.data()), 4 * 90, 90, 33, ours.view);
  Planes reference = Swscale(pic, AV_PIX_FMT_YUV444P);
  CHECK(MaxDifference(ours.y, reference.y) <= 1);
  CHECK(MaxDifference(ours.u, reference.u) <= 1);
  CHECK(MaxDifference(ours.v, reference.v) <= 1);
}

TEST_CASE("white, black and greys land on the limited-range code values", "[encode][yuv]") {
  for (std::uint32_t level : {0u, 1u, 128u, 254u, 255u}) {
    std::vector<std::uint32_t> pic(4 * 4, 0xff000000u | level << 16 | level << 8 | level);
    Planes out(4, 4, 2, 2);
    std::vector<std::uint32_t> scratch;
    ArgbToYuv420(reinterpret_cast<const std::uint8_t*>(pic.data()), 16, 4, 4, out.view, scratch);
    int expected = static_cast<int>(16 + 219.0 * level / 255 + 0.5);
    INFO("level " << level);
    CHECK(static_cast<int>(out.y[5]) == expected);
    CHECK(static_cast<int>(out.u[3]) == 128);
    CHECK(static_cast<int>(out.v[3]) == 128);
  }
}

TEST_CASE("the AVX-512, AVX2 and portable 4:2:0 conversions give the same bytes", "[encode][yuv]") {
  if (!YuvHasSimd()) WARN("this CPU has no AVX2: both paths are the portable one");
  // Widths around the vector steps (64 and 32 luma, 8 column sums, 8 chroma samples), random
  // pixels with any alpha, and the test picture's flat areas and edges
  for (auto [w, h] : {std::pair{2, 2}, std::pair{30, 6}, std::pair{32, 4}, std::pair{34, 8},
                      std::pair{48, 10}, std::pair{66, 2}, std::pair{96, 4}, std::pair{130, 6},
                      std::pair{1920, 24}, std::pair{854, 14}}) {
    INFO(w << "x" << h);
    Picture pic = TestPicture(w, h);
    Pcg32 rng(static_cast<std::uint64_t>(w * 131 + h));
    for (std::size_t i = 0; i < pic.argb.size(); i += 3) pic.argb[i] = rng.NextU32();
    Planes fast(w, h, w / 2, h / 2), avx2(w, h, w / 2, h / 2), portable(w, h, w / 2, h / 2);
    std::vector<std::uint32_t> scratch;
    const auto* data = reinterpret_cast<const std::uint8_t*>(pic.argb.data());
    ArgbToYuv420(data, 4 * w, w, h, fast.view, scratch, YuvPath::Fastest);
    ArgbToYuv420(data, 4 * w, w, h, avx2.view, scratch, YuvPath::Avx2);
    ArgbToYuv420(data, 4 * w, w, h, portable.view, scratch, YuvPath::Portable);
    CHECK(fast.y == portable.y);
    CHECK(fast.u == portable.u);
    CHECK(fast.v == portable.v);
    CHECK(avx2.y == portable.y);
    CHECK(avx2.u == portable.u);
    CHECK(avx2.v == portable.v);
  }
}
