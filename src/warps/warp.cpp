#include "warps/warp.h"

#include <fmt/format.h>
#include <cassert>
#include <cmath>
#include <utility>

#include "warps/adapter.h"

namespace warpreel {

std::string_view DomainName(Domain d) {
  switch (d) {
    case Domain::Square:
      return "square [0,1)^2";
    case Domain::Cube:
      return "cube [0,1)^3";
    case Domain::Disk:
      return "unit disk";
    case Domain::Hemisphere:
      return "hemisphere";
    case Domain::Sphere:
      return "sphere";
    case Domain::Strip:
      return "strip [0,1) x [0,inf)";
    case Domain::Plane:
      return "R^2";
    case Domain::Space:
      return "R^3";
    case Domain::Triangle:
      return "triangle p q r";
  }
  return "?";
}

Measure DomainMeasure(Domain d) {
  switch (d) {
    case Domain::Hemisphere:
    case Domain::Sphere:
      return Measure::SolidAngle;
    case Domain::Cube:
    case Domain::Space:
      return Measure::Volume;
    default:
      return Measure::Area;
  }
}

double JacobianDeterminant(Domain d, const std::array<Vec3, 3>& dx) {
  switch (d) {
    case Domain::Cube:
    case Domain::Space:
      return std::abs(glm::dot(dx[0], glm::cross(dx[1], dx[2])));
    case Domain::Hemisphere:
    case Domain::Sphere:
    case Domain::Triangle:
      return glm::length(glm::cross(dx[0], dx[1]));
    default:
      return std::abs(dx[0].x * dx[1].y - dx[0].y * dx[1].x);
  }
}

int DomainDimension(Domain d) {
  switch (d) {
    case Domain::Cube:
    case Domain::Hemisphere:
    case Domain::Sphere:
    case Domain::Space:
    case Domain::Triangle:
      return 3;
    default:
      return 2;
  }
}

WarpParams::WarpParams(std::span<const ParamSpec> specs) : specs_(specs) {
  int scalars = 0, vectors = 0;
  for (const ParamSpec& spec : specs) {
    if (spec.vector) {
      assert(vectors < kMaxVectors);
      vectors_[vectors++] = Vec3(spec.initial[0], spec.initial[1], spec.initial[2]);
    } else {
      assert(scalars < kMaxScalars);
      scalars_[scalars++] = spec.initial[0];
    }
  }
}

double* WarpParams::Scalar(std::string_view name) {
  return const_cast<double*>(std::as_const(*this).Scalar(name));
}
const double* WarpParams::Scalar(std::string_view name) const {
  int slot = ScalarSlot(specs_, name);
  return slot < 0 ? nullptr : &scalars_[slot];
}
Vec3* WarpParams::Vector(std::string_view name) {
  return const_cast<Vec3*>(std::as_const(*this).Vector(name));
}
const Vec3* WarpParams::Vector(std::string_view name) const {
  int slot = VectorSlot(specs_, name);
  return slot < 0 ? nullptr : &vectors_[slot];
}

std::string ValidateParamRanges(std::span<const ParamSpec> specs, const WarpParams& params) {
  for (const ParamSpec& spec : specs) {
    if (spec.vector) {
      const Vec3* v = params.Vector(spec.name);
      if (!v) return fmt::format("unknown vector parameter \"{}\"", spec.name);
      if (!std::isfinite(v->x) || !std::isfinite(v->y) || !std::isfinite(v->z))
        return fmt::format("{} must be finite", spec.name);
      continue;
    }
    const double* x = params.Scalar(spec.name);
    if (!x) return fmt::format("unknown parameter \"{}\"", spec.name);
    if (!std::isfinite(*x)) return fmt::format("{} must be a finite number, not {}", spec.name, *x);
    bool below = spec.min_open ? *x <= spec.min : *x < spec.min;
    bool above = spec.max_open ? *x >= spec.max : *x > spec.max;
    if (below || above)
      return fmt::format("{} = {} is outside {}{}, {}{}", spec.name, *x, spec.min_open ? '(' : '[',
                         spec.min, spec.max, spec.max_open ? ')' : ']');
  }
  return {};
}

void Warp::sample_each(const double* u, int stride, int n, const WarpParams& params,
                       Vec3* out) const {
  for (int i = 0; i < n; ++i)
    out[i] = sample(std::span<const double>(u + std::size_t(i) * stride, stride), params);
}

}  // namespace warpreel
