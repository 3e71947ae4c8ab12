// The deterministic look-alike of the paper's zebrafish data (SPEC §13).
//
// Shapes are defined in normalized coordinates u in [-1, 1] per axis, so any dims
// scale the whole phantom. Small features (nuclei, tubes) are made round in voxel
// units by measuring distances in "metric" coordinates P_a = u_a * n_a / min(n),
// which are isotropic for isotropic spacing. Randomness comes from splitmix64, an
// integer generator defined here (not <random>'s distributions, whose output is
// implementation-defined). The result is deterministic for a given build and any
// thread count: every voxel is written by one thread with a fixed order of
// operations. Float arithmetic uses only correctly rounded operations (+, -, *, /,
// sqrt) and exact ones (min, max, abs, floor), so builds without FMA contraction
// or excess precision agree across platforms too.
//
// Anatomy: a smooth union of ellipsoids (hindbrain, two tectal lobes, forebrain,
// tail) with a dim interior, a bright shell just under the surface and 900
// nucleus-like blobs. Expression: two large cell bodies with axons that
// cross the midline and run posteriorly, a commissure between the tectal lobes and
// three clusters of small blobs in the head; masked to where the anatomy is > 0.
// Both are exactly 0 outside the body, which empty-space skipping relies on.
#include "volren/phantom.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "volren/error.hpp"
#include "volren/limits.hpp"

namespace volren {

namespace {

/// splitmix64 (Steele, Lea, Flood 2014): tiny, full period, platform independent.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1) with 24 bits, exactly representable as float.
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

struct Ellipsoid {
  Vec3 centre;  ///< normalized coordinates
  Vec3 radii;   ///< normalized coordinates
};

// The body, anterior at -x. Chosen so the smooth union stays inside |u| < 0.97.
constexpr Ellipsoid kBody[] = {
    {{0.25f, 0.0f, 0.0f}, {0.70f, 0.45f, 0.50f}},      // hindbrain
    {{-0.35f, -0.30f, 0.10f}, {0.38f, 0.36f, 0.45f}},  // tectum, left
    {{-0.35f, 0.30f, 0.10f}, {0.38f, 0.36f, 0.45f}},   // tectum, right
    {{-0.70f, 0.0f, -0.10f}, {0.24f, 0.36f, 0.34f}},   // forebrain
    {{0.75f, 0.0f, -0.05f}, {0.20f, 0.22f, 0.28f}},    // caudal hindbrain
};
constexpr int kBodyCount = static_cast<int>(sizeof(kBody) / sizeof(kBody[0]));

// Smooth minimum of squared ellipsoid radii; it lies within [min - k/4, min].
constexpr float kSmoothK = 0.3f;
// Any voxel whose smallest squared ellipsoid radius is >= this is outside the body.
constexpr float kOutsideBound = 1.0f + 0.25f * kSmoothK;

constexpr float kInteriorLevel = 0.10f;  // dim tissue between the nuclei
constexpr float kShellLevel = 0.85f;     // the bright surface layer
constexpr float kShellCentre = 0.95f;    // in units of the body "radius" rho
constexpr float kShellHalfWidth = 0.05f;
constexpr float kBlobRhoMax = 0.85f;  // nuclei stay inside the shell
constexpr int kNucleusCount = 900;

inline float smin(float a, float b, float k) {
  const float h = std::max(k - std::fabs(a - b), 0.0f) / k;
  return std::min(a, b) - h * h * k * 0.25f;
}

inline float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

/// Normalized coordinate of voxel centre i along an axis of n voxels.
inline float voxel_u(std::ptrdiff_t i, std::size_t n) {
  return 2.0f * (static_cast<float>(i) + 0.5f) / static_cast<float>(n) - 1.0f;
}

/// Body "radius" rho: < 1 inside, >= 1 outside (squared smooth union, then sqrt).
float body_rho(float u, float v, float w) {
  float s = 0.0f;
  for (int e = 0; e < kBodyCount; ++e) {
    const Ellipsoid& el = kBody[e];
    const float dx = (u - el.centre.x) / el.radii.x;
    const float dy = (v - el.centre.y) / el.radii.y;
    const float dz = (w - el.centre.z) / el.radii.z;
    const float r2 = dx * dx + dy * dy + dz * dz;
    s = e == 0 ? r2 : smin(s, r2, kSmoothK);
  }
  return std::sqrt(std::max(s, 0.0f));
}

float anatomy_base(float rho) {
  if (!(rho < 1.0f)) return 0.0f;
  const float interior = kInteriorLevel * (1.0f - smoothstep(0.90f, 1.0f, rho));
  const float t = (rho - kShellCentre) / kShellHalfWidth;
  const float bump = std::fabs(t) < 1.0f ? (1.0f - t * t) * (1.0f - t * t) : 0.0f;
  return interior + kShellLevel * bump;
}

/// A blob (segment of length 0) or a tube, splatted with compact support.
struct Primitive {
  Vec3 a, b;     ///< segment end points, metric coordinates
  float radius;  ///< metric units
  float amplitude;
  int power;             ///< value = amplitude * (1 - d^2/r^2)^power
  std::ptrdiff_t lo[3];  ///< inclusive voxel bounding box
  std::ptrdiff_t hi[3];
};

struct Grid {
  std::size_t n[3];
  float scale[3];  ///< metric = normalized * scale
};

Grid make_grid(const Dims& d) {
  Grid g{{d.x, d.y, d.z}, {}};
  const float m = static_cast<float>(std::min({d.x, d.y, d.z}));
  for (int a = 0; a < 3; ++a) g.scale[a] = static_cast<float>(g.n[a]) / m;
  return g;
}

Vec3 to_metric(const Grid& g, Vec3 u) {
  return {u.x * g.scale[0], u.y * g.scale[1], u.z * g.scale[2]};
}

/// A primitive between normalized points a and b with its voxel bounding box.
Primitive make_primitive(const Grid& g, Vec3 a_norm, Vec3 b_norm, float radius, float amplitude,
                         int power) {
  Primitive p{to_metric(g, a_norm), to_metric(g, b_norm), radius, amplitude, power, {}, {}};
  for (int ax = 0; ax < 3; ++ax) {
    const float lo_m = std::min(p.a[ax], p.b[ax]) - radius;
    const float hi_m = std::max(p.a[ax], p.b[ax]) + radius;
    const float n = static_cast<float>(g.n[ax]);
    // Voxel i has centre u = 2(i + 0.5)/n - 1, i.e. i = (u + 1) n / 2 - 0.5.
    const float ilo = (lo_m / g.scale[ax] + 1.0f) * n * 0.5f - 0.5f;
    const float ihi = (hi_m / g.scale[ax] + 1.0f) * n * 0.5f - 0.5f;
    const auto last = static_cast<std::ptrdiff_t>(g.n[ax]) - 1;
    p.lo[ax] =
        std::clamp(static_cast<std::ptrdiff_t>(std::floor(ilo)), std::ptrdiff_t{0}, last + 1);
    p.hi[ax] = std::clamp(static_cast<std::ptrdiff_t>(std::ceil(ihi)), std::ptrdiff_t{-1}, last);
  }
  return p;
}

/// Adds the primitive's contribution to row-major slice k (nx*ny floats).
void splat(const Grid& g, const Primitive& p, std::ptrdiff_t k, float* slice) {
  if (k < p.lo[2] || k > p.hi[2]) return;
  const Vec3 ab = p.b - p.a;
  const float ab2 = dot(ab, ab);
  const float inv_r2 = 1.0f / (p.radius * p.radius);
  const float pz = voxel_u(k, g.n[2]) * g.scale[2];
  for (std::ptrdiff_t j = p.lo[1]; j <= p.hi[1]; ++j) {
    const float py = voxel_u(j, g.n[1]) * g.scale[1];
    float* row = slice + static_cast<std::size_t>(j) * g.n[0];
    for (std::ptrdiff_t i = p.lo[0]; i <= p.hi[0]; ++i) {
      const Vec3 q{voxel_u(i, g.n[0]) * g.scale[0], py, pz};
      Vec3 d = q - p.a;
      if (ab2 > 0.0f) {
        const float t = std::clamp(dot(d, ab) / ab2, 0.0f, 1.0f);
        d = d - t * ab;
      }
      const float x = 1.0f - dot(d, d) * inv_r2;
      if (x <= 0.0f) continue;
      float v = x;
      for (int e = 1; e < p.power; ++e) v *= x;
      row[i] += p.amplitude * v;
    }
  }
}

std::vector<Primitive> make_nuclei(const Grid& g, SplitMix64& rng) {
  std::vector<Primitive> out;
  out.reserve(kNucleusCount);
  // Rejection sampling inside the body's bounding box; the bound on tries keeps
  // the loop finite whatever the constants become.
  for (int tries = 0; tries < 100 * kNucleusCount && static_cast<int>(out.size()) < kNucleusCount;
       ++tries) {
    const Vec3 c{rng.uniform(-0.95f, 0.95f), rng.uniform(-0.70f, 0.70f),
                 rng.uniform(-0.65f, 0.65f)};
    const float radius = rng.uniform(0.010f, 0.028f);
    const float amplitude = rng.uniform(0.25f, 0.60f);
    if (!(body_rho(c.x, c.y, c.z) < kBlobRhoMax)) continue;
    out.push_back(make_primitive(g, c, c, radius, amplitude, 3));
  }
  return out;
}

std::vector<Primitive> make_structure(const Grid& g, SplitMix64& rng) {
  std::vector<Primitive> out;
  // Two large cell bodies in the hindbrain whose axons cross the midline and run
  // posteriorly (the Mauthner-cell pattern that the 3A10 antibody labels).
  for (float side : {-1.0f, 1.0f}) {
    const Vec3 soma{0.05f, 0.11f * side, -0.12f};
    const Vec3 chiasm{0.12f, -0.03f * side, -0.20f};
    const Vec3 tail{0.82f, -0.04f * side, -0.20f};
    out.push_back(make_primitive(g, soma, soma, 0.06f, 1.0f, 2));
    out.push_back(make_primitive(g, soma, chiasm, 0.02f, 0.8f, 2));
    out.push_back(make_primitive(g, chiasm, tail, 0.02f, 0.8f, 2));
  }
  // A commissure between the tectal lobes.
  out.push_back(
      make_primitive(g, {-0.40f, -0.30f, 0.18f}, {-0.40f, 0.30f, 0.18f}, 0.015f, 0.6f, 2));
  // Clusters of small cells: both tecta and the forebrain.
  const Vec3 clusters[] = {{-0.40f, -0.30f, 0.18f}, {-0.40f, 0.30f, 0.18f}, {-0.72f, 0.0f, -0.08f}};
  for (const Vec3& centre : clusters) {
    for (int b = 0; b < 24; ++b) {
      // Braced lists evaluate left to right; function arguments would not.
      const Vec3 c{centre.x + rng.uniform(-0.08f, 0.08f), centre.y + rng.uniform(-0.10f, 0.10f),
                   centre.z + rng.uniform(-0.10f, 0.10f)};
      const float radius = rng.uniform(0.015f, 0.030f);
      const float amplitude = rng.uniform(0.5f, 1.0f);
      out.push_back(make_primitive(g, c, c, radius, amplitude, 3));
    }
  }
  return out;
}

/// Index range [first, last] of row voxels that may lie inside the body; empty
/// when first > last. Conservative: a skipped voxel has min_e r2_e >= kOutsideBound,
/// hence smin >= 1 and rho >= 1.
void body_row_range(const Grid& g, float v, float w, std::ptrdiff_t& first, std::ptrdiff_t& last) {
  float ulo = 2.0f, uhi = -2.0f;
  for (const Ellipsoid& el : kBody) {
    const float dy = (v - el.centre.y) / el.radii.y;
    const float dz = (w - el.centre.z) / el.radii.z;
    const float rest = kOutsideBound - (dy * dy + dz * dz);
    if (rest <= 0.0f) continue;
    const float half = el.radii.x * std::sqrt(rest);
    ulo = std::min(ulo, el.centre.x - half);
    uhi = std::max(uhi, el.centre.x + half);
  }
  const auto n = static_cast<std::ptrdiff_t>(g.n[0]);
  if (ulo > uhi) {
    first = 0;
    last = -1;
    return;
  }
  const float nf = static_cast<float>(g.n[0]);
  // One voxel of margin against rounding in the conversion.
  first = std::max<std::ptrdiff_t>(
      0, static_cast<std::ptrdiff_t>(std::floor((ulo + 1.0f) * nf * 0.5f - 0.5f)) - 1);
  last = std::min<std::ptrdiff_t>(
      n - 1, static_cast<std::ptrdiff_t>(std::ceil((uhi + 1.0f) * nf * 0.5f - 0.5f)) + 1);
}

/// Fills slice k of both channels. Every voxel is written exactly once, by one
/// thread, with a fixed order of operations.
void fill_slice(const Grid& g, const std::vector<Primitive>& nuclei,
                const std::vector<Primitive>& structure, std::ptrdiff_t k, float* anatomy,
                float* expression) {
  for (const Primitive& p : nuclei) splat(g, p, k, anatomy);
  for (const Primitive& p : structure) splat(g, p, k, expression);
  const float w = voxel_u(k, g.n[2]);
  for (std::size_t j = 0; j < g.n[1]; ++j) {
    const float v = voxel_u(static_cast<std::ptrdiff_t>(j), g.n[1]);
    float* a_row = anatomy + j * g.n[0];
    float* e_row = expression + j * g.n[0];
    std::ptrdiff_t first, last;
    body_row_range(g, v, w, first, last);
    for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(g.n[0]); ++i) {
      float a = 0.0f;
      if (i >= first && i <= last) {
        const float rho = body_rho(voxel_u(i, g.n[0]), v, w);
        if (rho < 1.0f) {
          a = std::min(1.0f, anatomy_base(rho) + a_row[i]);
        }
      }
      a_row[i] = a;
      e_row[i] = a > 0.0f ? std::min(1.0f, e_row[i]) : 0.0f;
    }
  }
}

}  // namespace

Phantom make_phantom(const PhantomOptions& options) {
  const Dims& d = options.dims;
  if (d.x == 0 || d.y == 0 || d.z == 0) {
    throw Error(ErrorCategory::invalid_argument, "dims",
                "each of x, y, z must be >= 1, got " + std::to_string(d.x) + "x" +
                    std::to_string(d.y) + "x" + std::to_string(d.z));
  }
  if (options.threads < 0) {
    throw Error(ErrorCategory::invalid_argument, "threads",
                "must be >= 0 (0 = all hardware threads), got " + std::to_string(options.threads));
  }
  const std::size_t count = d.count();  // throws on overflow
  const Grid g = make_grid(d);

  // The seed selects the nucleus and cluster layout; the body is fixed.
  SplitMix64 rng(0x5EEDF15B0DA7A5EDull ^ (static_cast<std::uint64_t>(options.seed) << 17));
  const std::vector<Primitive> nuclei = make_nuclei(g, rng);
  const std::vector<Primitive> structure = make_structure(g, rng);

  // Before the layout work, so an absurd size fails at once.
  check_host_allocation(count, 2 * sizeof(float), "dims");
  std::vector<float> anatomy, expression;
  try {
    anatomy.assign(count, 0.0f);
    expression.assign(count, 0.0f);
  } catch (const std::bad_alloc&) {
    throw Error(ErrorCategory::out_of_host_memory, "dims",
                "two float32 volumes of " + std::to_string(count) + " voxels (" +
                    std::to_string(2 * count * sizeof(float)) + " bytes) could not be allocated");
  }

  int threads = options.threads;
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), d.z));

  const std::size_t slice = d.x * d.y;
  std::atomic<std::size_t> next_slice{0};
  auto worker = [&] {
    for (std::size_t k = next_slice++; k < d.z; k = next_slice++) {
      fill_slice(g, nuclei, structure, static_cast<std::ptrdiff_t>(k), anatomy.data() + k * slice,
                 expression.data() + k * slice);
    }
  };
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads) - 1);
    try {
      for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    } catch (const std::system_error&) {
      // Fewer threads only slow things down: the slices are shared dynamically.
    }
    worker();
    for (std::thread& t : pool) t.join();
  }

  Phantom out{Volume::from_vector(d, std::move(anatomy)),
              Volume::from_vector(d, std::move(expression)),
              {1.0f, 1.0f, 1.0f}};
  return out;
}

}  // namespace volren
