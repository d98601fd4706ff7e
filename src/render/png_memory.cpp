#include "render/png_memory.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <zlib.h>

namespace warpreel {
namespace {

void Put32(std::string& out, std::uint32_t v) {
  const char bytes[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                         static_cast<char>(v >> 8), static_cast<char>(v)};
  out.append(bytes, 4);
}

// length, type, data, CRC of type and data
void Chunk(std::string& out, const char* type, const std::string& data) {
  Put32(out, static_cast<std::uint32_t>(data.size()));
  std::size_t start = out.size();
  out.append(type, 4);
  out += data;
  uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(out.data() + start),
                    static_cast<uInt>(out.size() - start));
  Put32(out, static_cast<std::uint32_t>(crc));
}

}  // namespace

std::string EncodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.stride < 4 * image.width ||
      image.pixels.size() < std::size_t(image.stride) * image.height)
    throw std::invalid_argument("cannot encode a PNG: not an ARGB32 image");
  const int w = image.width, h = image.height;
  auto pixel = [&](int x, int y) {
    std::uint32_t p;
    std::memcpy(&p, image.pixels.data() + std::size_t(y) * image.stride + 4 * std::size_t(x), 4);
    return p;
  };
  bool opaque = true;
  for (int y = 0; y < h && opaque; ++y)
    for (int x = 0; x < w; ++x)
      if ((pixel(x, y) >> 24) != 0xff) {
        opaque = false;
        break;
      }
  const int channels = opaque ? 3 : 4;
  const std::size_t row_bytes = std::size_t(w) * channels;

  // Each row as PNG bytes (RGB, or straight RGBA from Cairo's premultiplied ARGB), then the Sub
  // filter: a dark background and flat fills become runs of zeros, which deflate's run-length
  // strategy packs fast and small. One fixed filter and Z_RLE instead of libpng's level 6 and
  // per-row filter search (as Cairo writes): a 1080p still of 10k dots in ~15 ms instead of
  // ~110 ms, and no larger (883 kB against Cairo's 890 kB for the same disk of dots; zlib level 1
  // made it 927 kB, with 3% more instructions for the whole still). Rows are deflated as they
  // are made, so no copy of the whole picture is held (or zeroed) first.
  z_stream z{};
  if (deflateInit2(&z, 1, Z_DEFLATED, 15, 8, Z_RLE) != Z_OK)
    throw std::runtime_error("cannot encode a PNG: zlib would not start");
  std::string compressed;
  compressed.reserve(std::size_t(w) * h / 4);
  std::vector<std::uint8_t> row(row_bytes), filtered(row_bytes + 1);
  std::vector<std::uint8_t> chunk(1 << 16);
  auto pump = [&](int flush) {
    do {
      z.next_out = chunk.data();
      z.avail_out = static_cast<uInt>(chunk.size());
      int status = deflate(&z, flush);
      if (status == Z_STREAM_ERROR) {
        deflateEnd(&z);
        throw std::runtime_error("cannot encode a PNG: zlib failed");
      }
      compressed.append(reinterpret_cast<const char*>(chunk.data()), chunk.size() - z.avail_out);
    } while (z.avail_out == 0);
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint32_t p = pixel(x, y);
      std::uint8_t a = static_cast<std::uint8_t>(p >> 24);
      std::uint8_t r = static_cast<std::uint8_t>(p >> 16), g = static_cast<std::uint8_t>(p >> 8),
                   b = static_cast<std::uint8_t>(p);
      if (!opaque && a != 0xff && a != 0) {
        r = static_cast<std::uint8_t>((r * 255 + a / 2) / a);
        g = static_cast<std::uint8_t>((g * 255 + a / 2) / a);
        b = static_cast<std::uint8_t>((b * 255 + a / 2) / a);
      }
      std::uint8_t* q = row.data() + std::size_t(x) * channels;
      q[0] = r, q[1] = g, q[2] = b;
      if (!opaque) q[3] = a;
    }
    filtered[0] = 1;  // Sub
    for (std::size_t i = 0; i < row_bytes; ++i)
      filtered[1 + i] =
          static_cast<std::uint8_t>(row[i] - (i >= std::size_t(channels) ? row[i - channels] : 0));
    z.next_in = filtered.data();
    z.avail_in = static_cast<uInt>(filtered.size());
    pump(Z_NO_FLUSH);
  }
  pump(Z_FINISH);
  deflateEnd(&z);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  Put32(header, static_cast<std::uint32_t>(w));
  Put32(header, static_cast<std::uint32_t>(h));
  header += static_cast<char>(8);               // bits per channel
  header += static_cast<char>(opaque ? 2 : 6);  // RGB or RGBA
  header += std::string("\0\0\0", 3);           // deflate, adaptive filtering, no interlace
  Chunk(png, "IHDR", header);
  Chunk(png, "IDAT", compressed);
  Chunk(png, "IEND", "");
  return png;
}

}  // namespace warpreel
