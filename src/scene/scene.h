#pragma once
// A scene as the rest of the program sees it: validated, with every default filled in.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "math/integrand.h"
#include "math/pointsets.h"
#include "scene/estimator_spec.h"
#include "warps/warp.h"

namespace warpreel {

enum class Precision { Double, Float };
enum class Easing { Linear, Smooth, Cubic };
/// How a stage's points travel into it: straight (along the sphere between spherical stages), or
/// rolled into a cylinder and pressed onto the sphere (from a square onto a hemisphere or sphere).
enum class Move { Straight, RollPress };

/// A parameter value at a time; t is seconds from the start of the stage's transition.
struct Keyframe {
  double t = 0;
  double value = 0;
};

/// A numeric warp parameter changing over time, eased between its keyframes.
struct ParamTrack {
  std::string name;
  std::vector<Keyframe> keys;  ///< sorted by t, at least one
  Easing easing = Easing::Smooth;
};

struct Stage {
  const Warp* warp = nullptr;
  std::string label;        ///< drawn with the stage; defaults to the warp's name
  std::string label_where;  ///< "file:line:col" of label, for errors about its math
  double hold = 1.0;        ///< seconds shown still
  double transition = 1.5;  ///< seconds of the move into this stage (ignored for the first)
  Move move = Move::Straight;  ///< how the points travel into this stage
  WarpParams params;
  std::vector<ParamTrack> tracks;  ///< keyframed parameters
  Precision precision = Precision::Double;
  const Integrand* integrand = nullptr;  ///< draw each point with its weight f/pdf, print the estimate
  std::string where;  ///< "file:line:col" of the stage table, for messages
};

struct View {
  double elevation_deg = 24;       ///< camera elevation for 3D stages
  double azimuth_deg = -60;        ///< starting azimuth for 3D stages
  double orbit_deg_per_s = 9;      ///< the slow orbit while a 3D stage is shown
  double scale = 1.0;              ///< world units zoom
  bool grid_lines = false;         ///< warped lines of constant u1 and u2
  int grid_resolution = 8;         ///< lines per axis
  double dot_radius = 0;           ///< px at 1080p; 0 picks from the point count
  bool show_axes = true;
  /// Colour each point by the density the stage's map derives at it (log scale, with a colour
  /// bar) instead of by its u.
  bool color_density = false;
};

/// A panel of Monte Carlo estimates: a histogram of M estimates that builds up over the
/// animation, one step per sample count N, with the true and predicted values marked.
struct ChartPanel {
  EstimatorSpec estimator;         ///< estimator.samples is replaced by each of sample_counts
  std::vector<int> sample_counts;  ///< N of each step
  double step = 4.0;               ///< seconds per step
  std::optional<std::array<double, 2>> range;  ///< the x range; shared across panels when unset
  std::string label;
  std::string label_where;  ///< "file:line:col" of label, for errors about its math
};

/// One chain of stages drawn in its own part of the frame.
struct Panel {
  std::string title;
  std::string title_where;  ///< "file:line:col" of title, for errors about its math
  std::vector<Stage> stages;
  std::optional<View> view;  ///< this panel's camera, where it differs from the scene's
  std::optional<ChartPanel> chart;  ///< set for chart panels, which have no stages
};

/// Points drawn emphasised through every stage.
struct Highlight {
  std::vector<int> ids;
  float radius_scale = 1.8f;
  bool dim_others = true;
};


struct Scene {
  std::string name;   ///< file stem or built-in name: default output is <name>.mp4
  std::string title;
  std::string title_where;  ///< "file:line:col" of title, for errors about its math
  std::string source; ///< path or "built-in <name>"
  Pattern pattern = Pattern::Jittered;
  int count = 1024;
  std::uint64_t seed = 1;
  std::vector<std::array<double, 4>> explicit_u;
  int dimension = 2;  ///< the largest number of uniforms any warp of the scene reads
  /// The scene's own warps ([[warp]] tables); its stages may point into them.
  std::vector<std::shared_ptr<const Warp>> warps;
  std::vector<Panel> panels;
  View view;
  Highlight highlight;
};

}  // namespace warpreel
