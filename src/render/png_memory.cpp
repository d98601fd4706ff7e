#include "render/png_memory.h"

#include <memory>
#include <stdexcept>

#include <cairo.h>
#include <fmt/format.h>

namespace warpreel {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};

cairo_status_t AppendBytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string EncodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.stride != cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, image.width) ||
      image.pixels.size() < std::size_t(image.stride) * image.height)
    throw std::invalid_argument("cannot encode a PNG: not an ARGB32 image");
  // Cairo only reads the pixels while it encodes; the const_cast never leads to a write
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(cairo_image_surface_create_for_data(
      const_cast<unsigned char*>(image.pixels.data()), CAIRO_FORMAT_ARGB32, image.width,
      image.height, image.stride));
  if (cairo_status_t status = cairo_surface_status(surface.get()); status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(fmt::format("cannot create a {}x{} Cairo surface: {}", image.width,
                                         image.height, cairo_status_to_string(status)));
  std::string png;
  png.reserve(std::size_t(image.width) * image.height / 2);
  if (cairo_status_t status = cairo_surface_write_to_png_stream(surface.get(), AppendBytes, &png);
      status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(
        fmt::format("cannot encode a PNG: {}", cairo_status_to_string(status)));
  return png;
}

}  // namespace warpreel
