#pragma once
// The runtime face of a warp: a map from uniforms u in [0,1)^d to a domain, with its density and,
// where one exists, its inverse. Each family header defines warps as small structs with
// templated Sample<T>; registry.cpp wraps them into this interface.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "math/vecmath.h"

namespace warpreel {

/// Where a warp's samples live. Outputs are always Vec3; planar domains leave z = 0.
enum class Domain {
  Square,      ///< [0,1)^2
  Cube,        ///< [0,1)^3
  Disk,        ///< the unit disk in the xy plane
  Hemisphere,  ///< unit vectors with z >= 0
  Sphere,      ///< unit vectors
  Strip,       ///< [0,1) x [0, inf): x = u1, y a 1D variate
  Plane,       ///< R^2
  Space,       ///< R^3
  Triangle,    ///< the triangle p, q, r (world coordinates)
};

/// The measure a pdf is expressed in.
enum class Measure { Area, SolidAngle, Volume };

std::string_view DomainName(Domain d);
Measure DomainMeasure(Domain d);
/// Number of coordinates of a sample: 2 for planar domains, 3 otherwise.
int DomainDimension(Domain d);
/// How much a map with these Jacobian columns dx/du_i stretches a cell of u, in the domain's
/// measure: |det| of the 2x2 (x, y) part on planar domains (square, disk, strip, plane), of the
/// 3x3 on volumes (cube, space), and the area element |dx/du1 x dx/du2| on surfaces (sphere,
/// hemisphere, triangle). The density the map produces at x(u) is k / this for a k-to-1 map.
double JacobianDeterminant(Domain d, const std::array<Vec3, 3>& dx);

/// A parameter a warp declares. Everything that reads or sets parameters (the scene loader,
/// `--set`, keyframes, validation, `serve`'s sliders, `list`, the CSV) reads this, never a name.
struct ParamSpec {
  std::string_view name;
  bool vector = false;  ///< a Vec3 (triangle vertices, wi) rather than a scalar
  double min = -1e300, max = 1e300;
  bool min_open = false, max_open = false;  ///< whether the bounds themselves are excluded
  std::string_view doc;
  std::array<double, 3> initial{};  ///< the default value (a scalar's is initial[0])
  /// The practical part of the valid range, for a slider; both 0: the valid range if it is
  /// finite, else 10 either side of the value.
  double slider_min = 0, slider_max = 0;
  bool log_scale = false;  ///< a slider moves its logarithm (roughness, concentration, rate)
};

/// A warp's parameter values, in the order of its ParamSpec list: scalars in one array, vectors
/// in another. A warp reads its own through constant slots (ScalarSlot, VectorSlot), the rest of
/// the program by name.
class WarpParams {
 public:
  static constexpr int kMaxScalars = 32, kMaxVectors = 4;

  WarpParams() = default;  ///< a warp without parameters
  /// The defaults of these specs (which must outlive the object, as a warp's do).
  explicit WarpParams(std::span<const ParamSpec> specs);

  double scalar(int slot) const { return scalars_[slot]; }
  const Vec3& vector(int slot) const { return vectors_[slot]; }
  double& scalar(int slot) { return scalars_[slot]; }
  Vec3& vector(int slot) { return vectors_[slot]; }
  std::span<const ParamSpec> specs() const { return specs_; }

  /// The scalar parameter of that name, or nullptr.
  double* Scalar(std::string_view name);
  const double* Scalar(std::string_view name) const;
  /// The vector parameter of that name, or nullptr.
  Vec3* Vector(std::string_view name);
  const Vec3* Vector(std::string_view name) const;

  friend bool operator==(const WarpParams& a, const WarpParams& b) {
    return a.scalars_ == b.scalars_ && a.vectors_ == b.vectors_;
  }

 private:
  std::span<const ParamSpec> specs_;
  std::array<double, kMaxScalars> scalars_{};
  std::array<Vec3, kMaxVectors> vectors_{};
};

/// The slot of the scalar parameter `name` among specs (-1 when there is none): the index a warp
/// reads it at, params.scalar(slot), worked out at compile time for a built-in warp.
constexpr int ScalarSlot(std::span<const ParamSpec> specs, std::string_view name) {
  int slot = 0;
  for (const ParamSpec& spec : specs) {
    if (spec.vector) continue;
    if (spec.name == name) return slot;
    ++slot;
  }
  return -1;
}
/// Likewise for a vector parameter, params.vector(slot).
constexpr int VectorSlot(std::span<const ParamSpec> specs, std::string_view name) {
  int slot = 0;
  for (const ParamSpec& spec : specs) {
    if (!spec.vector) continue;
    if (spec.name == name) return slot;
    ++slot;
  }
  return -1;
}

class Warp {
 public:
  virtual ~Warp() = default;
  virtual std::string_view name() const = 0;
  /// One line for `warpreel list`, with the formula.
  virtual std::string_view description() const = 0;
  virtual Domain domain() const = 0;
  Measure measure() const { return DomainMeasure(domain()); }
  /// How many uniforms the warp reads (2, 3 or 4).
  virtual int dimension() const = 0;
  virtual std::span<const ParamSpec> params() const = 0;
  /// The declared defaults of params().
  WarpParams defaults() const { return WarpParams(params()); }
  /// True for warps that do not sample the pdf they claim: triangle_barycentric_naive's pdf() is
  /// the uniform 1/A a reader would assume, and `warpreel check` is expected to reject it.
  virtual bool expected_to_fail_check() const = 0;
  /// False for a scene's own warp that states no pdf: pdf() is then NaN, and `check` tests the
  /// map's own density only.
  virtual bool has_pdf() const { return true; }
  /// How far the density the map really samples may lie from pdf() (relative), for a warp whose
  /// map approximates the one its pdf describes; 0: exactly (up to rounding).
  virtual double density_tolerance() const { return 0; }
  /// Settings besides the defaults that `warpreel check` tests (roughnesses, asymmetries).
  virtual std::vector<WarpParams> check_variants() const = 0;

  /// Sample: u holds at least dimension() values in [0, 1).
  virtual Vec3 sample(std::span<const double> u, const WarpParams& params) const = 0;
  virtual Vec3f sample(std::span<const float> u, const WarpParams& params) const = 0;
  /// sample() of n points, the i-th's uniforms at u + stride i (stride >= dimension()), into
  /// out[0, n): the same values, without a virtual call per point, and with what a warp keeps
  /// between calls (GGX: each point's azimuth).
  virtual void sample_each(const double* u, int stride, int n, const WarpParams& params,
                           Vec3* out) const;
  /// The density of x in the domain's measure (per area, per steradian, per volume).
  virtual double pdf(const Vec3& x, const WarpParams& params) const = 0;
  /// u such that sample(u) == x, where the warp has an inverse.
  virtual std::optional<std::array<double, 4>> invert(const Vec3& x,
                                                      const WarpParams& params) const = 0;
  virtual bool invertible() const = 0;
  /// The columns dx/du_i (i < dimension(), at most 3) of the map's Jacobian at u, exact where
  /// the warp can give them (built-in warps, by dual numbers); nullopt where it cannot, and the
  /// derivatives are then taken by differences of sample() (stats/jacobian.h).
  virtual std::optional<std::array<Vec3, 3>> derivatives(std::span<const double> u,
                                                         const WarpParams& params) const {
    (void)u, (void)params;
    return std::nullopt;
  }
  /// An empty string when params are valid for this warp, else what is wrong.
  virtual std::string validate(const WarpParams& params) const = 0;
};

/// The warp of that name, or nullptr.
const Warp* FindWarp(std::string_view name);
/// Every registered warp, in table order.
std::span<const Warp* const> AllWarps();

}  // namespace warpreel
