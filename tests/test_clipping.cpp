// Clip planes and boxes (docs/clipping.md): the CPU renderer against closed forms of a uniform
// box, against the per-sample float64 evaluation (support/reference_clipping), bit for bit
// against the unclipped render where a clip removes nothing, and the validation rules.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/integrator.hpp"
#include "core/sampler.hpp"
#include "render/prepare.hpp"
#include "support/blobs.hpp"
#include "support/reference.hpp"
#include "support/reference_clipping.hpp"
#include "volren/clipping.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/renderer.hpp"

namespace volren {
namespace {

Image render(std::span<const Pass> passes, const Camera& camera, int w, int h) {
  Renderer renderer({.backend = Backend::cpu});
  return renderer.render(passes, camera, w, h);
}
Image render(const Pass& pass, const Camera& camera, int w, int h) {
  return render(std::span<const Pass>(&pass, 1), camera, w, h);
}

bool same_bits(const Image& a, const Image& b) {
  return a.rgba.size() == b.rgba.size() &&
         std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)) == 0;
}

// --- Closed forms on a uniform cube ---
//
// E = A = constant: the box is [-1, 1]^3 and every sample has the same alpha = 1 - exp(-a*Delta),
// so with tau = 1 a ray that keeps a segment of length L has S_a = 1 - exp(-a*Delta*K) with K
// the samples in it, K*Delta = L up to one step.

constexpr int kSize = 5;
constexpr float kStep = 1e-3f;

Pass uniform_cube(float a) {
  Pass p;
  p.emission = Volume::constant(a);
  p.absorption = Volume::constant(a);
  p.step = kStep;
  p.opacity_threshold = 1.0f;
  return p;
}

// A camera far away with a long lens: rays run almost along +z and enter and leave the cube
// through its z faces (every pixel's ray stays within |x|, |y| < 0.6 inside it).
constexpr double kDistance = 30.0;
constexpr double kFocal = 40.0;
Camera far_camera() {
  Camera c;
  c.distance = static_cast<float>(kDistance);
  c.focal_length = static_cast<float>(kFocal);
  return c;
}

// The ray direction of pixel (px, py) of far_camera(), in double (SPEC §3).
struct Dir {
  double x, y, z;
};
Dir ray_dir(int px, int py) {
  const double u = 2.0 * (px + 0.5) / kSize - 1.0;
  const double v = 2.0 * (py + 0.5) / kSize - 1.0;
  const double f = kFocal, len = std::sqrt(u * u + v * v + f * f);
  return {u / len, v / len, f / len};
}

double alpha_of(const Image& img, int px, int py) {
  return img.rgba[(static_cast<std::size_t>(py) * kSize + px) * 4 + 3];
}

TEST(Clipping, PlaneThroughTheMiddleHalvesTheOpticalDepth) {
  const float a = 0.5f;
  Pass whole = uniform_cube(a);
  Pass half = whole;
  half.clipping.planes.push_back({{0.0f, 0.0f, 1.0f}, 0.0f});  // keeps z >= 0
  const Image full_img = render(whole, far_camera(), kSize, kSize);
  const Image half_img = render(half, far_camera(), kSize, kSize);
  for (int py = 0; py < kSize; ++py) {
    for (int px = 0; px < kSize; ++px) {
      const double L = 2.0 / ray_dir(px, py).z;  // chord through the z faces
      // One step of tolerance on the segment length: a*Delta*exp(-a*L') on alpha.
      EXPECT_NEAR(alpha_of(full_img, px, py), 1.0 - std::exp(-a * L), 1.5 * a * kStep);
      EXPECT_NEAR(alpha_of(half_img, px, py), 1.0 - std::exp(-a * L / 2.0), 1.5 * a * kStep);
    }
  }
}

TEST(Clipping, PlaneKeepsTheSideItsNormalPointsTo) {
  const float a = 0.5f;
  // Keeps z >= 0.5 (normal +z) and z <= 0.5 (normal -z, offset -0.5): a quarter and three
  // quarters of the chord; a non-unit normal describes the same plane.
  Pass back = uniform_cube(a), front = uniform_cube(a);
  back.clipping.planes.push_back({{0.0f, 0.0f, 4.0f}, 0.5f});
  front.clipping.planes.push_back({{0.0f, 0.0f, -1.0f}, -0.5f});
  const Image b = render(back, far_camera(), kSize, kSize);
  const Image f = render(front, far_camera(), kSize, kSize);
  const double L = 2.0 / ray_dir(2, 2).z;
  EXPECT_NEAR(alpha_of(b, 2, 2), 1.0 - std::exp(-a * L / 4.0), 1.5 * a * kStep);
  EXPECT_NEAR(alpha_of(f, 2, 2), 1.0 - std::exp(-a * 3.0 * L / 4.0), 1.5 * a * kStep);
}

TEST(Clipping, BoxClipGivesTheBoxChord) {
  const float a = 2.0f;
  Pass pass = uniform_cube(a);
  // A box of edges 0.8 x 0.6 x 1.0 turned 30 degrees about z: its z faces stay z faces, so a
  // ray that is inside its rectangle at z = -0.5 and at z = 0.5 crosses it from one to the
  // other (chord 1/w_z); a ray outside it at both misses it.
  ClipBox box;
  box.size = {0.8f, 0.6f, 1.0f};
  box.rotation = rotation_z(30.0);
  pass.clipping.boxes.push_back(box);
  const Image img = render(pass, far_camera(), kSize, kSize);
  const double c = std::cos(30.0 * 3.14159265358979323846 / 180.0),
               s = std::sin(30.0 * 3.14159265358979323846 / 180.0);
  const auto inside_rectangle = [&](const Dir& w, double z) {
    const double t = (z + kDistance) / w.z;  // the eye is at (0, 0, -d)
    const double x = t * w.x, y = t * w.y;
    return std::abs(c * x + s * y) <= 0.4 && std::abs(-s * x + c * y) <= 0.3;
  };
  int through = 0, missed = 0;
  for (int py = 0; py < kSize; ++py) {
    for (int px = 0; px < kSize; ++px) {
      const Dir w = ray_dir(px, py);
      const bool in_front = inside_rectangle(w, -0.5), in_back = inside_rectangle(w, 0.5);
      if (in_front && in_back) {
        EXPECT_NEAR(alpha_of(img, px, py), 1.0 - std::exp(-a * 1.0 / w.z), 1.5 * a * kStep);
        ++through;
      } else if (!in_front && !in_back) {
        EXPECT_EQ(alpha_of(img, px, py), 0.0);
        ++missed;
      }
    }
  }
  EXPECT_GE(through, 5);
  EXPECT_GE(missed, 4);
}

TEST(Clipping, PhysicalUnitsAreElementSizeUnitsFromTheCentre) {
  const float a = 2.0f;
  // A constant E has n_x = 1: with element size 10, the box's x extent (2 world units) is 10
  // physical units, so 1 physical unit is 0.2 world units.
  Pass pass = uniform_cube(a);
  pass.element_size = {10.0f, 10.0f, 10.0f};
  ClipBox box;
  box.center = {0.0f, 0.0f, 1.5f};  // world z = 0.3
  box.size = {4.0f, 4.0f, 2.0f};    // world 0.8 x 0.8 x 0.4: z in [0.1, 0.5]
  box.units = ClipUnits::physical;
  pass.clipping.boxes.push_back(box);
  Pass plane_pass = uniform_cube(a);
  plane_pass.element_size = {10.0f, 10.0f, 10.0f};
  plane_pass.clipping.planes.push_back(
      ClipPlane::through({0.0f, 0.0f, -2.5f}, {0.0f, 0.0f, 1.0f}, ClipUnits::physical));
  const Image img = render(pass, far_camera(), kSize, kSize);
  const Image plane_img = render(plane_pass, far_camera(), kSize, kSize);
  const double wz = ray_dir(2, 2).z;
  EXPECT_NEAR(alpha_of(img, 2, 2), 1.0 - std::exp(-a * 0.4 / wz), 1.5 * a * kStep);
  // z >= -0.5 world: three quarters of the chord.
  EXPECT_NEAR(alpha_of(plane_img, 2, 2), 1.0 - std::exp(-a * 1.5 / wz), 1.5 * a * kStep);
}

TEST(Clipping, RegionsMissingTheRayLeaveItEmpty) {
  Pass pass = uniform_cube(1.0f);
  pass.clipping.planes.push_back({{0.0f, 0.0f, 1.0f}, 0.2f});   // z >= 0.2
  pass.clipping.planes.push_back({{0.0f, 0.0f, -1.0f}, 0.1f});  // z <= -0.1
  const Image img = render(pass, far_camera(), kSize, kSize);
  for (float v : img.rgba) EXPECT_EQ(v, 0.0f);
}

// --- Clips that remove nothing change nothing, bit for bit ---

Pass lit_blob_pass() {
  static const Volume e = test::blob_volume({24, 20, 16}, 7, 6, {3.0f, 4.0f, 0.8f, 0.0f});
  static const Volume hg = henyey_greenstein(16, 0.6f);
  Pass pass = test::lit_pass(e, e, hg);
  pass.factors.absorption = 8.0f;
  return pass;
}

TEST(Clipping, ClipsThatCutNothingChangeNothingBitForBit) {
  Camera camera;
  camera.rotate(20, -30, 10);
  const Pass plain = lit_blob_pass();
  const Image reference = render(plain, camera, 32, 24);
  Pass missing = plain;
  // b = (1, 1, 0.67) after the spacing (1, 1.2, 0.8) of 24 x 20 x 16 voxels.
  missing.clipping.planes.push_back({{1.0f, 0.0f, 0.0f}, -1.5f});   // x >= -1.5
  missing.clipping.planes.push_back({{0.3f, -0.2f, 0.9f}, -3.0f});  // far below
  ClipBox around;                                                   // holds the box
  around.size = {5.0f, 6.0f, 7.0f};
  around.rotation = rotation_y(40.0) * rotation_x(25.0);
  missing.clipping.boxes.push_back(around);
  const Image clipped = render(missing, camera, 32, 24);
  EXPECT_TRUE(same_bits(reference, clipped));
  double sum = 0.0;
  for (float v : reference.rgba) sum += v;
  EXPECT_GT(sum, 1.0);  // the scene renders something
}

// --- Against the float64 per-sample evaluation ---

Volume smooth_volume(Dims n, double cx, double cy, double cz) {
  std::vector<float> v(n.count());
  for (std::size_t k = 0; k < n.z; ++k)
    for (std::size_t j = 0; j < n.y; ++j)
      for (std::size_t i = 0; i < n.x; ++i) {
        const double x = (i + 0.5) / n.x - cx, y = (j + 0.5) / n.y - cy, z = (k + 0.5) / n.z - cz;
        v[i + n.x * (j + n.y * k)] = static_cast<float>(std::exp(-(x * x + y * y + z * z) / 0.08) +
                                                        0.3 * std::exp(-(x * x) / 0.02));
      }
  return Volume::from_vector(n, std::move(v));
}

struct ReferenceCase {
  const char* name;
  Clipping clipping;
  Vec3 element_size;
};

TEST(Clipping, MatchesTheFloat64ReferenceWithinTheAccuracyContract) {
  const Volume e = smooth_volume({20, 16, 12}, 0.45, 0.55, 0.5);
  const Volume a = smooth_volume({10, 8, 6}, 0.5, 0.5, 0.45);
  ClipBox turned;
  turned.center = {0.1f, -0.05f, 0.0f};
  turned.size = {1.1f, 0.7f, 0.9f};
  turned.rotation = rotation_z(25.0) * rotation_x(-35.0);
  ClipBox physical_box;
  physical_box.center = {2.0f, 0.0f, -1.0f};
  physical_box.size = {12.0f, 10.0f, 8.0f};
  physical_box.rotation = rotation_y(15.0);
  physical_box.units = ClipUnits::physical;
  const ReferenceCase cases[] = {
      {"one oblique plane", {{{{0.4f, -0.3f, 0.8f}, 0.05f}}, {}}, {1.0f, 1.0f, 1.0f}},
      {"two planes (a wedge)",
       {{{{1.0f, 0.2f, 0.0f}, -0.2f}, {{-0.3f, 1.0f, 0.4f}, -0.1f}}, {}},
       {1.0f, 1.25f, 0.9f}},
      {"an oriented box", {{}, {turned}}, {1.0f, 1.0f, 1.0f}},
      {"plane, box and physical box",
       {{{{0.0f, 0.6f, 1.0f}, -8.0f, ClipUnits::physical}}, {turned, physical_box}},
       {0.7f, 0.9f, 1.2f}},
  };
  Camera camera;
  camera.rotate(-25, 35, 10);
  camera.distance = 5.0f;
  for (const ReferenceCase& c : cases) {
    SCOPED_TRACE(c.name);
    Pass pass;
    pass.emission = e;
    pass.absorption = a;
    pass.factors = {2.0f, 9.0f, 1.0f};
    pass.color = {1.0f, 0.7f, 0.4f};
    pass.element_size = c.element_size;
    pass.clipping = c.clipping;
    const Image img = render(pass, camera, 40, 30);
    const std::vector<double> ref =
        test::reference_render_clipped(std::span<const Pass>(&pass, 1), camera, 40, 30);
    EXPECT_LT(test::relative_l2(img, ref), 1e-4);
    // The clip removed a visible part of the image.
    Pass unclipped = pass;
    unclipped.clipping = {};
    EXPECT_GT(test::relative_l2(render(unclipped, camera, 40, 30), ref), 0.05);
  }
}

TEST(Clipping, TheReferenceAgreesWithTheUnclippedReference) {
  // The per-sample evaluation without clip objects is the SPEC evaluation of reference.cpp.
  const Volume e = smooth_volume({12, 10, 8}, 0.5, 0.4, 0.5);
  Pass pass;
  pass.emission = e;
  pass.absorption = e;
  pass.factors = {1.0f, 6.0f, 1.0f};
  Camera camera;
  camera.rotate(10, 20, 0);
  const auto clipped =
      test::reference_render_clipped(std::span<const Pass>(&pass, 1), camera, 16, 12);
  const auto plain = test::reference_render(std::span<const Pass>(&pass, 1), camera, 16, 12);
  double d = 0.0;
  for (std::size_t i = 0; i < plain.size(); ++i) d = std::max(d, std::abs(plain[i] - clipped[i]));
  EXPECT_LT(d, 1e-12);
}

// --- The sample grid: clipping removes samples, it never moves them ---

TEST(Clipping, KeptSamplesAreThoseOfTheUnclippedGridInsideTheRegion) {
  Pass pass = lit_blob_pass();
  pass.clipping.planes.push_back({{0.2f, 0.1f, 1.0f}, 0.1f});
  ClipBox box;
  box.size = {1.2f, 1.4f, 1.0f};
  box.rotation = rotation_x(30.0);
  pass.clipping.boxes.push_back(box);
  Camera camera;
  camera.rotate(15, 25, 0);
  const detail::PreparedScene scene = detail::prepare_scene(std::span<const Pass>(&pass, 1), camera,
                                                            24, 18, 1 << 16, [](const Warning&) {});
  core::PassParams clipped = scene.passes[0].params;
  clipped.clips = scene.passes[0].clips.data();
  core::PassParams plain = clipped;
  plain.clip_count = 0;
  int rays_cut = 0;
  for (int py = 0; py < 18; ++py) {
    for (int px = 0; px < 24; ++px) {
      const core::Ray ray = core::camera_ray(scene.camera, px, py);
      const core::RaySamples all = core::ray_samples(plain, ray);
      const core::RaySamples kept = core::ray_samples(clipped, ray);
      if (kept.count == 0) continue;
      EXPECT_EQ(kept.t0, all.t0);  // the same grid
      ++rays_cut;
      for (int k = 0; k < all.count; ++k) {
        const float t = all.t0 + static_cast<float>(k) * plain.step;
        const Vec3 p = ray.origin + t * ray.dir;
        const bool inside = test::reference_inside_clipping(pass, p.x, p.y, p.z);
        const bool taken = k >= kept.first && k < kept.count;
        // Float rounding may decide a sample within 1e-5 of a clip surface either way.
        if (inside != taken) {
          const Vec3 pb = ray.origin + (t + 1e-5f) * ray.dir;
          const Vec3 pa = ray.origin + (t - 1e-5f) * ray.dir;
          EXPECT_NE(test::reference_inside_clipping(pass, pa.x, pa.y, pa.z),
                    test::reference_inside_clipping(pass, pb.x, pb.y, pb.z))
              << "pixel " << px << "," << py << " sample " << k;
        }
      }
    }
  }
  EXPECT_GT(rays_cut, 50);
}

TEST(Clipping, SegmentedRaysGiveTheWholeClippedRay) {
  // The CUDA backend cuts long rays into segments (core::segment_start): over the clipped
  // samples, put together by combine_segments, they give integrate_ray's result.
  Pass pass = lit_blob_pass();
  pass.opacity_threshold = 0.9f;
  pass.clipping.planes.push_back({{0.1f, 0.0f, 1.0f}, -0.2f});
  pass.clipping.planes.push_back({{0.0f, 0.3f, -1.0f}, -0.4f});
  Camera camera;
  camera.rotate(5, 10, 0);
  const detail::PreparedScene scene = detail::prepare_scene(std::span<const Pass>(&pass, 1), camera,
                                                            16, 12, 1 << 16, [](const Warning&) {});
  core::PassParams p = scene.passes[0].params;
  p.lights = scene.passes[0].lights.data();
  p.clips = scene.passes[0].clips.data();
  const auto view = [](const Volume& v) {
    return core::VolumeView{v.data(), v.type(), int(v.dims().x), int(v.dims().y), int(v.dims().z)};
  };
  const Volume& e = *pass.emission;
  core::SoftwareSampler s;
  s.emission = {static_cast<const float*>(e.data()), int(e.dims().x), int(e.dims().y),
                int(e.dims().z)};
  s.absorption = view(e);
  s.absorption_is_emission = true;
  s.reflection = view(pass.reflection);
  s.illumination = view(*pass.illumination);
  for (int py = 0; py < 12; ++py) {
    for (int px = 0; px < 16; ++px) {
      const core::Ray ray = core::camera_ray(scene.camera, px, py);
      const core::Rgba whole = core::integrate_ray(p, s, ray);
      const core::RaySamples span = core::ray_samples(p, ray);
      for (int segments : {2, 5}) {
        std::vector<core::Rgba> parts;
        for (int k = 0; k < segments; ++k) {
          parts.push_back(
              core::integrate_samples(p, s, ray, span, core::segment_start(span, k, segments),
                                      core::segment_start(span, k + 1, segments), core::Rgba{}));
        }
        const core::Rgba joined =
            core::combine_segments(p, s, ray, segments, [&](int k) { return parts[k]; });
        EXPECT_NEAR(joined.a, whole.a, 1e-5f);
        EXPECT_NEAR(joined.r, whole.r, 1e-5f * (1.0f + std::abs(whole.r)));
      }
    }
  }
}

// --- Validation ---

void expect_error(const Pass& pass, const char* argument) {
  Renderer renderer({.backend = Backend::cpu});
  try {
    renderer.render(pass, Camera{}, 4, 4);
    ADD_FAILURE() << "no error for " << argument;
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
    EXPECT_EQ(e.argument(), argument) << e.what();
  }
}

TEST(Clipping, BadClipObjectsAreErrorsNamingTheField) {
  const Pass base = uniform_cube(1.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  {
    Pass p = base;
    p.clipping.planes = {{{0, 0, 1}, 0}, {{0, 0, 0}, 0}};
    expect_error(p, "passes[0].clipping.planes[1].normal");
  }
  {
    Pass p = base;
    p.clipping.planes = {{{nan, 0, 1}, 0}};
    expect_error(p, "passes[0].clipping.planes[0].normal");
  }
  {
    Pass p = base;
    p.clipping.planes = {{{0, 0, 1}, inf}};
    expect_error(p, "passes[0].clipping.planes[0].offset");
  }
  for (Vec3 size : {Vec3{0, 1, 1}, Vec3{1, -1, 1}, Vec3{1, 1, nan}}) {
    Pass p = base;
    ClipBox b;
    b.size = size;
    p.clipping.boxes = {b};
    expect_error(p, "passes[0].clipping.boxes[0].size");
  }
  {
    Pass p = base;
    ClipBox b;
    b.center = {0, inf, 0};
    p.clipping.boxes = {b};
    expect_error(p, "passes[0].clipping.boxes[0].center");
  }
  {
    Pass p = base;
    ClipBox b;
    b.rotation.m[0][0] = 2.0f;
    p.clipping.boxes = {b};
    expect_error(p, "passes[0].clipping.boxes[0].rotation");
  }
  EXPECT_THROW(parse_clip_units("meters", "clip[0].units"), Error);
  try {
    parse_clip_units("meters", "clip[0].units");
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "clip[0].units");
  }
  EXPECT_THROW(ClipPlane::through({0, 0, 0}, {0, 0, 0}), Error);
  const ClipPlane p = ClipPlane::through({0.0f, 0.0f, 0.25f}, {0.0f, 0.0f, 2.0f});
  EXPECT_EQ(p.offset, 0.25f);
}

// --- Clipping in the other rendering modes ---
//
// A 16^3 ramp along z, v(voxel k) = k, over the box [-1, 1]^3: inside the voxel centres the
// trilinear sample at world z is 8z + 7.5 exactly, so the centre ray of far_camera() (along +z,
// pixel (2, 2)) sees v(z) = 8z + 7.5 and each mode's value over a clipped interval [z0, z1] is
// closed form: MIP v(z1), MinIP v(z0), average v((z0 + z1) / 2) (a linear ramp), within one step.

double v_of_z(double z) { return 8.0 * z + 7.5; }

Pass ramp_pass(RenderMode mode) {
  std::vector<float> data(16 * 16 * 16);
  for (std::size_t k = 0; k < 16; ++k) {
    for (std::size_t i = 0; i < 16 * 16; ++i) data[k * 256 + i] = static_cast<float>(k);
  }
  Pass p;
  p.emission = Volume::from_vector({16, 16, 16}, std::move(data));
  p.absorption = p.emission;
  p.step = kStep;
  p.mode = mode;
  return p;
}

const float* centre_pixel(const Image& img) { return img.pixel(kSize / 2, kSize / 2); }

TEST(ClippedModes, MipMinipAndAverageSeeOnlyTheKeptInterval) {
  const Camera cam = far_camera();
  const double tol = 8.0 * kStep + 1e-4;  // one step of the ramp, plus float rounding
  {
    Pass p = ramp_pass(RenderMode::mip);
    p.clipping.planes.push_back({{0.0f, 0.0f, -1.0f}, -0.25f});  // keeps z <= 0.25
    const Image img = render(p, cam, kSize, kSize);
    const float* px = centre_pixel(img);
    EXPECT_NEAR(px[0], v_of_z(0.25), tol);
    EXPECT_EQ(px[3], 1.0f);
  }
  {
    Pass p = ramp_pass(RenderMode::minip);
    p.clipping.planes.push_back({{0.0f, 0.0f, 1.0f}, -0.5f});  // keeps z >= -0.5
    const Image img = render(p, cam, kSize, kSize);
    const float* px = centre_pixel(img);
    EXPECT_NEAR(px[0], v_of_z(-0.5), tol);
  }
  {
    Pass p = ramp_pass(RenderMode::average);
    p.clipping.planes.push_back({{0.0f, 0.0f, -1.0f}, -0.25f});
    p.clipping.planes.push_back({{0.0f, 0.0f, 1.0f}, -0.5f});
    const Image img = render(p, cam, kSize, kSize);
    const float* px = centre_pixel(img);
    EXPECT_NEAR(px[0], v_of_z(-0.125), tol);
  }
}

TEST(ClippedModes, AnIsosurfaceBehindTheClipIsGoneAndOneInsideItIsCappedAtTheClip) {
  const Camera cam = far_camera();
  {
    // The level 12 lies at z = 0.5625, behind the kept z <= 0.25: no crossing.
    Pass p = ramp_pass(RenderMode::isosurface);
    p.iso_level = 12.0f;
    p.clipping.planes.push_back({{0.0f, 0.0f, -1.0f}, -0.25f});
    const Image img = render(p, cam, kSize, kSize);
    const float* px = centre_pixel(img);
    EXPECT_EQ(px[3], 0.0f);
  }
  {
    // The level 5 lies at z = -0.3125, in front of the kept z >= 0: the first kept sample is
    // already inside, so the surface is drawn at the clip, flat in the colour of the level.
    Pass p = ramp_pass(RenderMode::isosurface);
    p.iso_level = 5.0f;
    p.clipping.planes.push_back({{0.0f, 0.0f, 1.0f}, 0.0f});
    const Image img = render(p, cam, kSize, kSize);
    const float* px = centre_pixel(img);
    EXPECT_EQ(px[3], 1.0f);
    EXPECT_NEAR(px[0], 5.0, 1e-5);
  }
}

}  // namespace
}  // namespace volren
