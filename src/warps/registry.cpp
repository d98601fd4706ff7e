// Maps warp names to warps. Each family header's warps are listed once here, in table order.
#include <tuple>
#include <vector>

#include "warps/adapter.h"
#include "warps/disk.h"
#include "warps/gaussian.h"
#include "warps/hemisphere.h"
#include "warps/microfacet.h"
#include "warps/phase.h"
#include "warps/square.h"
#include "warps/triangle.h"

namespace warpreel {
namespace {

template <typename... W>
std::vector<const Warp*> Instances() {
  // Static objects, not new: they live as long as the program and LeakSanitizer sees no leak
  static const std::tuple<WarpOf<W>...> warps;
  return {&std::get<WarpOf<W>>(warps)...};
}

const std::vector<const Warp*>& Registry() {
  static const std::vector<const Warp*> kWarps =
      Instances<Square, Cube, UniformDiskPolar, UniformDiskConcentric, UniformHemisphere,
                CosineHemisphere, UniformSphere, Exponential, Rayleigh, BoxMuller,
                GaussianBoxMuller3D, GaussianInverseCdf3D, GaussianInverseCdf3DFast, TriangleFold,
                TriangleBarycentricNaive, TriangleBarycentricSqrt, TriangleLowDistortion, GgxNdf,
                GgxVndf, HenyeyGreenstein, VonMisesFisher>();
  return kWarps;
}

}  // namespace

const Warp* FindWarp(std::string_view name) {
  for (const Warp* w : Registry())
    if (w->name() == name) return w;
  return nullptr;
}

std::span<const Warp* const> AllWarps() { return Registry(); }

}  // namespace warpreel
