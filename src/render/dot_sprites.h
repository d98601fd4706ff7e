#pragma once
// Anti-aliased coverage sprites of dots, computed once per (radius, rim, subpixel offset) and
// cached, so that drawing a dot is one 8-bit blend per pixel instead of a Cairo path fill.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace warpreel {

/// Dot centres, radii and rims are quantised to 1/kDotSubpixels px (at most 1/32 px off).
inline constexpr int kDotSubpixels = 16;

/// Radii above this are drawn at this size by both backends: a sprite costs O(r^2) to build and
/// to keep per subpixel offset, and a sampling diagram has no use for dots this large.
inline constexpr float kMaxDotRadius = 64;

/// Pixels the blitter blends per step; sprite rows are padded to a multiple of it, so its inner
/// loop has a fixed trip count and compiles to vector code at -O2.
inline constexpr int kDotChunk = 4;

/// The 8-bit coverage of one dot shape at one subpixel offset, a byte per pixel: the blitter
/// spreads it over the four bytes of the ARGB32 pixel it blends into. (Stored four times per
/// pixel, with the rim's blend tabled, the sprites of dots with continuous radii took 4-6 times
/// the memory, far more than the cache, and the blend waited on its loads.)
/// The dot's centre lies in pixel (reach, reach); pixels past size in a row have coverage 0.
/// Its planes and spans are one block: a dot's blend reads its sprite from one place (dots sized
/// by weight use thousands of sprites a frame, each a wait on memory).
struct DotSprite {
  int size = 0;  ///< width and height of the covered square, px
  int reach = 0;
  int pitch = 0;  ///< pixels per stored row: size rounded up to kDotChunk
  bool has_ring = false;
  /// The disc of the dot's radius (pitch * size bytes); then, if has_ring, the rim's, an annulus
  /// centred on the disc's edge (as many); then per row the chunks [begin, end) where either is
  /// not zero, a byte each (the blitter's radii and rims make sprites at most 193 px wide).
  std::vector<std::uint8_t> bytes;

  std::size_t plane_bytes() const { return std::size_t(pitch) * size; }
  const std::uint8_t* fill() const { return bytes.data(); }
  /// Null if the dot has no rim.
  const std::uint8_t* ring() const { return has_ring ? bytes.data() + plane_bytes() : nullptr; }
  int span_begin(int row) const { return spans()[2 * row]; }
  int span_end(int row) const { return spans()[2 * row + 1]; }

 private:
  const std::uint8_t* spans() const { return bytes.data() + (has_ring ? 2 : 1) * plane_bytes(); }
};

/// Builds the sprite of a disc of radius radius_q and a rim of width outline_q (both in
/// 1/kDotSubpixels px) whose centre is (sx, sy)/kDotSubpixels px right of and below the top-left
/// corner of its centre pixel. The same sprite with portable (no vector instructions; for tests)
/// as without.
DotSprite MakeDotSprite(int radius_q, int outline_q, int sx, int sy, bool portable = false);

/// Sprites built once for all the rasterizers of a render, which draw on threads of their own:
/// a sprite one of them built, the others find (dots sized by weight have thousands of shapes
/// and offsets, and each thread built every one of them). It only grows, so its sprites stay
/// valid while it lives; past its budget the caches sharing it build in their own.
class SharedDotSprites {
 public:
  explicit SharedDotSprites(std::size_t budget_bytes = std::size_t(64) << 20)
      : budget_(budget_bytes) {}
  SharedDotSprites(const SharedDotSprites&) = delete;
  SharedDotSprites& operator=(const SharedDotSprites&) = delete;
  /// The sprite for MakeDotSprite(radius_q, outline_q, sx, sy), built by this thread on first
  /// use (or waited for a moment while another thread builds it); null past the budget, for a
  /// radius or rim beyond the blitter's, or while another thread takes longer than a build.
  const DotSprite* get(int radius_q, int outline_q, int sx, int sy);
  /// Where get() finds the sprite if its shape is here, built or not (to fetch its header).
  const DotSprite* slot(int radius_q, int outline_q, int sx, int sy) const {
    const Shape* shape = find(radius_q, outline_q);
    return shape ? &shape->slots[sy * kDotSubpixels + sx].sprite : nullptr;
  }
  /// The sprite get() returns if it is built already, else null: no lock, no build.
  const DotSprite* built(int radius_q, int outline_q, int sx, int sy) const {
    const Shape* shape = find(radius_q, outline_q);
    if (!shape) return nullptr;
    const Slot& slot = shape->slots[sy * kDotSubpixels + sx];
    return slot.state.load(std::memory_order_acquire) == kBuilt ? &slot.sprite : nullptr;
  }
  /// Bytes held by shapes and built sprites.
  std::size_t bytes() const { return bytes_.load(std::memory_order_relaxed); }

 private:
  struct alignas(64) Slot {              // a cache line each
    std::atomic<std::uint8_t> state{0};  ///< kEmpty, kBuilding, kBuilt
    DotSprite sprite;                    ///< read once state is kBuilt (acquire)
  };
  static constexpr std::uint8_t kEmpty = 0, kBuilding = 1, kBuilt = 2;
  struct Shape {
    int outline_q = 0;
    std::array<Slot, kDotSubpixels * kDotSubpixels> slots;
  };
  /// Radii up to kMaxDotRadius, and this many rim widths for each (a scene has one or two)
  static constexpr int kRadii = static_cast<int>(kMaxDotRadius) * kDotSubpixels + 1;
  static constexpr int kRims = 4;
  const Shape* find(int radius_q, int outline_q) const {
    if (radius_q < 0 || radius_q >= kRadii) return nullptr;
    for (int k = 0; k < kRims; ++k) {
      const Shape* shape = shapes_[radius_q * kRims + k].load(std::memory_order_acquire);
      if (!shape) return nullptr;
      if (shape->outline_q == outline_q) return shape;
    }
    return nullptr;
  }
  /// kRims slots a radius, filled in order; null past the last shape
  std::unique_ptr<std::atomic<Shape*>[]> shapes_ =
      std::make_unique<std::atomic<Shape*>[]>(kRadii * kRims);
  std::mutex adding_;  ///< held while a shape is added
  std::vector<std::unique_ptr<Shape>> owned_;
  std::atomic<std::size_t> bytes_{0};
  std::size_t budget_;
};

/// A cache of sprites, filled lazily: a frame only builds the shapes and offsets it uses.
class DotSprites {
 public:
  /// A cache that starts over whenever it holds more than budget_bytes (continuous radii, as
  /// for dots sized by weight, build many shapes). Sprites are pure functions of their key, so
  /// starting over never changes a pixel, only the time to draw.
  explicit DotSprites(std::size_t budget_bytes = std::size_t(64) << 20) : budget_(budget_bytes) {}
  /// The sprite for MakeDotSprite(radius_q, outline_q, sx, sy), built on first use. The
  /// reference stays valid until the cache starts over, which only a later call can do: while
  /// generation() is unchanged.
  const DotSprite& get(int radius_q, int outline_q, int sx, int sy);
  /// Where get() with these arguments will find the sprite, if its shape is known already
  /// (nullptr if not), built or not: for a caller that knows its next sprites a few dots ahead
  /// and fetches their headers. (The caller prefetches: GCC takes a function that only
  /// prefetches for one without effects and drops its calls.)
  const DotSprite* slot(int radius_q, int outline_q, int sx, int sy) const {
    // (no load of the local table's pointer: a wait on memory, a dot ahead of its blend)
    if (shared_)
      if (const DotSprite* s = shared_->slot(radius_q, outline_q, sx, sy)) return s;
    const Shape* shape = find(radius_q, outline_q);
    return shape ? &shape->offsets[sy * kDotSubpixels + sx] : nullptr;
  }
  /// Takes sprites from shared first, and builds new ones there while it has room.
  void share(std::shared_ptr<SharedDotSprites> shared) { shared_ = std::move(shared); }
  /// Counts the times the cache started over.
  std::uint64_t generation() const { return generation_; }
  /// Bytes held by built sprites.
  std::size_t bytes() const { return bytes_; }

 private:
  /// All subpixel offsets of one (radius, rim) shape; size == 0 marks an offset not built yet.
  struct Shape {
    std::vector<DotSprite> offsets = std::vector<DotSprite>(kDotSubpixels * kDotSubpixels);
  };
  /// The shapes of one radius, one per rim width (a scene has one or two: plain and
  /// emphasised dots).
  struct Outlined {
    int outline_q;
    std::unique_ptr<Shape> shape;
  };
  const Shape* find(int radius_q, int outline_q) const {
    if (radius_q < 0 || std::size_t(radius_q) >= by_radius_.size()) return nullptr;
    for (const Outlined& o : by_radius_[radius_q])
      if (o.outline_q == outline_q) return o.shape.get();
    return nullptr;
  }
  /// Indexed by radius_q (at most kMaxDotRadius * kDotSubpixels for the blitter's dots): dots
  /// sized by weight have nearly all their own radius, and a hash lookup per dot cost more
  /// than this array's.
  std::vector<std::vector<Outlined>> by_radius_;
  std::shared_ptr<SharedDotSprites> shared_;
  std::size_t budget_;
  std::size_t bytes_ = 0;
  std::uint64_t generation_ = 0;
};

}  // namespace warpreel
