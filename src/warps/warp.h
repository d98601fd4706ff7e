#pragma once
// The runtime face of a warp: a map from uniforms u in [0,1)^d to a domain, with its density and,
// where one exists, its inverse. Each family header defines warps as small structs with
// templated Sample<T>; registry.cpp wraps them into this interface.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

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

/// Every parameter any warp takes. A warp reads only the ones its ParamSpec lists.
struct WarpParams {
  double rate = 1.0;     ///< exponential / rayleigh rate lambda
  double alpha_x = 0.3;  ///< GGX roughness along x
  double alpha_y = 0.3;  ///< GGX roughness along y
  double g = 0.0;        ///< Henyey-Greenstein asymmetry, in (-1, 1)
  double kappa = 5.0;    ///< von Mises-Fisher concentration, >= 0
  Vec3 p{-1.0, -0.8, 0.0}, q{1.0, -0.8, 0.0}, r{-0.2, 0.9, 0.0};  ///< triangle vertices
  Vec3 wi{0.6, 0.0, 0.8};                                         ///< GGX VNDF view direction

  /// The scalar parameter of that name, or nullptr.
  double* Scalar(std::string_view name);
  const double* Scalar(std::string_view name) const;
  /// The vector parameter of that name, or nullptr.
  Vec3* Vector(std::string_view name);
  const Vec3* Vector(std::string_view name) const;
};

/// A parameter a warp reads, with its valid range (for validation and `warpreel list`).
struct ParamSpec {
  std::string_view name;
  bool vector = false;  ///< a Vec3 (triangle vertices, wi) rather than a scalar
  double min = -1e300, max = 1e300;
  bool min_open = false, max_open = false;  ///< whether the bounds themselves are excluded
  std::string_view doc;
};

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
  /// True for warps that do not sample the pdf they claim: triangle_barycentric_naive's pdf() is
  /// the uniform 1/A a reader would assume, and `warpreel check` is expected to reject it.
  virtual bool expected_to_fail_check() const = 0;

  /// Sample: u holds at least dimension() values in [0, 1).
  virtual Vec3 sample(std::span<const double> u, const WarpParams& params) const = 0;
  virtual Vec3f sample(std::span<const float> u, const WarpParams& params) const = 0;
  /// The density of x in the domain's measure (per area, per steradian, per volume).
  virtual double pdf(const Vec3& x, const WarpParams& params) const = 0;
  /// u such that sample(u) == x, where the warp has an inverse.
  virtual std::optional<std::array<double, 4>> invert(const Vec3& x,
                                                      const WarpParams& params) const = 0;
  virtual bool invertible() const = 0;
  /// An empty string when params are valid for this warp, else what is wrong.
  virtual std::string validate(const WarpParams& params) const = 0;
};

/// The warp of that name, or nullptr.
const Warp* FindWarp(std::string_view name);
/// Every registered warp, in table order.
std::span<const Warp* const> AllWarps();

}  // namespace warpreel
