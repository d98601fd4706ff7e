#pragma once
// PNG in memory, for answering an HTTP request without a temporary file.
#include <string>

#include "render/raster.h"

namespace warpreel {

/// The image encoded as PNG bytes (via Cairo); throws std::runtime_error on failure.
std::string EncodePng(const Image& image);

}  // namespace warpreel
