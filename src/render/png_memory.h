#pragma once
// PNG in memory, for answering an HTTP request without a temporary file.
#include <string>

#include "render/raster.h"

namespace warpreel {

/// The image encoded as PNG bytes (8-bit RGB when opaque, else RGBA); throws std::runtime_error.
std::string EncodePng(const Image& image);

}  // namespace warpreel
