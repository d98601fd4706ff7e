#pragma once
// Private to src/encode: the converters that turn Cairo frames into encoder frames.
#include <memory>

#include "encode/libav.h"

namespace warpreel {

/// Cairo ARGB32 to planar YUV (yuv420p or yuv444p) by ArgbToYuv420/444 (encode/yuv.h): BT.709 matrix, limited range, chroma sited
/// as H.264 and MPEG-2 assume (left, vertically centred), which is what y4m's C420mpeg2 says.
std::unique_ptr<FrameConverter> MakeYuvConverter(int width, int height, AVPixelFormat format);

/// Cairo ARGB32 copied as AV_PIX_FMT_RGB32, the format palettegen and paletteuse read.
std::unique_ptr<FrameConverter> MakeRgbConverter(int width, int height);

/// Throws EncodeError unless width and height can be stored as 4:2:0.
void CheckEvenSize(int width, int height, std::string_view format);

}  // namespace warpreel
