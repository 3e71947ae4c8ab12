// Camera presets (docs/conventions.md, "Named views"): each named view against its matrix
// written here, orbit(azimuth, elevation) against the closed form, look_at by projecting points
// through the SPEC §3 camera model in double precision, a left and a right render of an
// asymmetric volume against each other's mirror image, and the scene keys (view, look_at,
// azimuth/elevation, in "camera" and in camera keyframes) with their conflicts.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "volren/animation.hpp"
#include "volren/camera.hpp"
#include "volren/error.hpp"
#include "volren/frames.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/volume.hpp"

namespace {

using M3 = std::array<std::array<double, 3>, 3>;
using V3 = std::array<double, 3>;

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

M3 rx(double deg) {
  const double c = std::cos(rad(deg)), s = std::sin(rad(deg));
  return M3{{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
M3 ry(double deg) {
  const double c = std::cos(rad(deg)), s = std::sin(rad(deg));
  return M3{{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
M3 mul(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

void expect_matrix_near(const volren::Mat3& actual, const M3& expected, double tol,
                        const std::string& what) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(actual.m[i][j], expected[i][j], tol)
          << what << " element (" << i << ", " << j << ")";
}

void expect_error(const std::function<void()>& fn, const std::string& argument,
                  const std::string& part) {
  try {
    fn();
    ADD_FAILURE() << "expected volren::Error naming " << argument;
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), volren::ErrorCategory::invalid_argument) << e.what();
    EXPECT_EQ(e.argument(), argument) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

/// Image coordinates (u, v) of world point p through the SPEC §3 camera: p - o in camera axes
/// (R^T (p - o)), then the pinhole division by its z^ component.
struct Projected {
  double u, v, depth;
};
Projected project(const volren::Camera& cam, V3 p) {
  const volren::Vec3 o = cam.eye();
  const double q[3] = {p[0] - o.x, p[1] - o.y, p[2] - o.z};
  double c[3] = {0, 0, 0};
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < 3; ++k) c[axis] += cam.rotation.m[k][axis] * q[k];
  }
  return {cam.focal_length * c[0] / c[2], cam.focal_length * c[1] / c[2], c[2]};
}

// --- Named views ---

// The matrices of docs/conventions.md, written out: columns x^, y^, z^.
struct ViewCase {
  volren::CameraView view;
  const char* name;
  M3 rotation;
  V3 eye_direction;  // unit vector from the box centre to the eye
};
const ViewCase kViewCases[] = {
    {volren::CameraView::front, "front", M3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, {0, 0, -1}},
    {volren::CameraView::back, "back", M3{{{-1, 0, 0}, {0, 1, 0}, {0, 0, -1}}}, {0, 0, 1}},
    {volren::CameraView::left, "left", M3{{{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}}, {-1, 0, 0}},
    {volren::CameraView::right, "right", M3{{{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}}, {1, 0, 0}},
    {volren::CameraView::top, "top", M3{{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}, {0, -1, 0}},
    {volren::CameraView::bottom, "bottom", M3{{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}}, {0, 1, 0}},
};

TEST(CameraViews, EachViewIsItsMatrixExactly) {
  for (const ViewCase& c : kViewCases) {
    const volren::Mat3 r = volren::camera_view_rotation(c.view);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_EQ(r.m[i][j], static_cast<float>(c.rotation[i][j]))
            << c.name << " element (" << i << ", " << j << ")";
    volren::Camera cam;
    cam.distance = 5.0f;
    cam.set_view(c.view);
    const volren::Vec3 eye = cam.eye();
    EXPECT_FLOAT_EQ(eye.x, 5.0 * c.eye_direction[0]) << c.name;
    EXPECT_FLOAT_EQ(eye.y, 5.0 * c.eye_direction[1]) << c.name;
    EXPECT_FLOAT_EQ(eye.z, 5.0 * c.eye_direction[2]) << c.name;
    EXPECT_NO_THROW(cam.validate()) << c.name;
    EXPECT_EQ(volren::parse_camera_view(c.name), c.view);
    EXPECT_STREQ(volren::to_string(c.view), c.name);
  }
}

TEST(CameraViews, DefaultCameraIsTheFrontView) {
  const volren::Camera cam;
  const volren::Mat3 front = volren::camera_view_rotation(volren::CameraView::front);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(cam.rotation.m[i][j], front.m[i][j]);
}

TEST(CameraViews, ViewsAreTheFrontCameraTurned) {
  // left/right/back turn about the vertical axis, top/bottom about the horizontal one.
  const std::pair<volren::CameraView, M3> turned[] = {{volren::CameraView::back, ry(180)},
                                                      {volren::CameraView::left, ry(90)},
                                                      {volren::CameraView::right, ry(-90)},
                                                      {volren::CameraView::top, rx(-90)},
                                                      {volren::CameraView::bottom, rx(90)}};
  for (const auto& [view, m] : turned) {
    expect_matrix_near(volren::camera_view_rotation(view), m, 1e-12, volren::to_string(view));
  }
}

TEST(CameraViews, TopShowsWhatTheFrontViewShowsAtTheTopOfTheImage) {
  // Row 0 of the front view is its most negative v, i.e. world -y: the top view's eye is there,
  // and it shows the front side (world -z) at the bottom of its image (v > 0).
  volren::Camera top;
  top.set_view(volren::CameraView::top);
  EXPECT_LT(top.eye().y, 0.0f);
  EXPECT_GT(project(top, {0, 0, -0.5}).v, 0.0);
  // The left view's eye is on the side the front view shows at the left (u < 0).
  volren::Camera left;
  left.set_view(volren::CameraView::left);
  EXPECT_LT(project(volren::Camera{}, {-0.5, 0, 0}).u, 0.0);
  EXPECT_LT(left.eye().x, 0.0f);
}

TEST(CameraViews, UnknownNameListsTheViews) {
  expect_error([] { (void)volren::parse_camera_view("side", "camera.view"); }, "camera.view",
               "front, back, left, right, top, bottom");
}

// --- Orbit ---

TEST(CameraOrbit, MatchesTheClosedForm) {
  for (double az : {0.0, 30.0, -75.0, 90.0, 180.0, 400.0}) {
    for (double el : {0.0, 20.0, -45.0, 89.0, 90.0, -90.0}) {
      volren::Camera cam;
      cam.distance = 4.0f;
      cam.orbit(az, el);
      const std::string what = "az " + std::to_string(az) + " el " + std::to_string(el);
      expect_matrix_near(cam.rotation, mul(ry(-az), rx(-el)), 1e-6, what);
      const double ca = std::cos(rad(az)), sa = std::sin(rad(az));
      const double ce = std::cos(rad(el)), se = std::sin(rad(el));
      const volren::Vec3 eye = cam.eye();
      EXPECT_NEAR(eye.x, 4.0 * sa * ce, 1e-5) << what;
      EXPECT_NEAR(eye.y, -4.0 * se, 1e-5) << what;
      EXPECT_NEAR(eye.z, -4.0 * ca * ce, 1e-5) << what;
      // x^ stays horizontal: no roll.
      EXPECT_NEAR(cam.rotation.m[1][0], 0.0, 1e-7) << what;
      EXPECT_NO_THROW(cam.validate()) << what;
    }
  }
}

TEST(CameraOrbit, QuarterTurnsAreTheNamedViews) {
  const std::pair<std::array<double, 2>, volren::CameraView> cases[] = {
      {{0, 0}, volren::CameraView::front},  {{90, 0}, volren::CameraView::right},
      {{-90, 0}, volren::CameraView::left}, {{180, 0}, volren::CameraView::back},
      {{0, 90}, volren::CameraView::top},   {{0, -90}, volren::CameraView::bottom}};
  for (const auto& [angles, view] : cases) {
    volren::Camera cam;
    cam.orbit(angles[0], angles[1]);
    const volren::Mat3 r = volren::camera_view_rotation(view);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_EQ(cam.rotation.m[i][j], r.m[i][j]) << volren::to_string(view);
  }
}

TEST(CameraOrbit, RejectsNonFiniteAndSteepAngles) {
  volren::Camera cam;
  expect_error([&] { cam.orbit(std::nan(""), 0); }, "azimuth", "finite");
  expect_error([&] { cam.orbit(0, 90.5); }, "elevation", "[-90, 90]");
  expect_error([&] { cam.orbit(0, -91); }, "elevation", "[-90, 90]");
  expect_error([&] { cam.orbit(0, std::numeric_limits<double>::infinity()); }, "elevation",
               "[-90, 90]");
}

// --- Look-at ---

TEST(CameraLookAt, TargetAtTheImageCentreAndUpInTheUpperHalf) {
  const V3 eyes[] = {{3, -2, 5}, {0, 0, -6}, {-4, 1, 0.5}, {0.1, 7, 0.2}};
  const V3 ups[] = {{0, -1, 0}, {0.3, -1, 0.2}, {0, 0, 1}, {1, 0, 0}};
  for (const V3& e : eyes) {
    for (const V3& up : ups) {
      const V3 dir{-e[0], -e[1], -e[2]};
      const double cross =
          std::hypot(up[1] * dir[2] - up[2] * dir[1], up[2] * dir[0] - up[0] * dir[2],
                     up[0] * dir[1] - up[1] * dir[0]);
      if (cross < 0.1 * std::hypot(dir[0], dir[1], dir[2])) continue;  // up ~ along the view
      volren::Camera cam;
      cam.look_at(
          {static_cast<float>(e[0]), static_cast<float>(e[1]), static_cast<float>(e[2])}, {0, 0, 0},
          {static_cast<float>(up[0]), static_cast<float>(up[1]), static_cast<float>(up[2])});
      EXPECT_NO_THROW(cam.validate());
      const volren::Vec3 o = cam.eye();
      EXPECT_NEAR(o.x, e[0], 1e-5);
      EXPECT_NEAR(o.y, e[1], 1e-5);
      EXPECT_NEAR(o.z, e[2], 1e-5);
      EXPECT_NEAR(cam.distance, std::hypot(e[0], e[1], e[2]), 1e-5);
      const Projected t = project(cam, {0, 0, 0});
      EXPECT_GT(t.depth, 0.0);
      EXPECT_NEAR(t.u, 0.0, 1e-6);
      EXPECT_NEAR(t.v, 0.0, 1e-6);
      // A point above the target is in the image's upper half: smaller v (row 0 is the top).
      const Projected above = project(cam, {0.1 * up[0], 0.1 * up[1], 0.1 * up[2]});
      EXPECT_LT(above.v, -1e-4);
      EXPECT_NEAR(above.u, 0.0, 1e-6);  // up is projected straight up
    }
  }
}

TEST(CameraLookAt, TargetOnTheLineThroughTheCentre) {
  volren::Camera cam;
  cam.look_at({0, 0, -6}, {0, 0, -2});  // between the eye and the centre
  EXPECT_NEAR(project(cam, {0, 0, -2}).u, 0.0, 1e-6);
  cam.look_at({2, 2, 2}, {-1, -1, -1});  // beyond the centre
  EXPECT_NEAR(project(cam, {-1, -1, -1}).v, 0.0, 1e-6);
}

TEST(CameraLookAt, RejectsWhatTheModelCannotShow) {
  volren::Camera cam;
  expect_error([&] { cam.look_at({0, 0, 0}); }, "eye", "box centre");
  expect_error([&] { cam.look_at({0, 0, -6}, {0, 0, -6}); }, "target", "differ from the eye");
  expect_error([&] { cam.look_at({0, 0, -6}, {1, 0, 0}); }, "target", "through the box centre");
  expect_error([&] { cam.look_at({0, 0, -6}, {0, 0, -9}); }, "target", "through the box centre");
  expect_error([&] { cam.look_at({0, 0, -6}, {0, 0, 0}, {0, 0, 2}); }, "up", "parallel");
  expect_error([&] { cam.look_at({0, 0, -6}, {0, 0, 0}, {0, 0, 0}); }, "up", "zero");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  expect_error([&] { cam.look_at({nan, 0, -6}); }, "eye", "finite");
  expect_error([&] { cam.look_at({0, 0, -6}, {0, nan, 0}); }, "target", "finite");
  expect_error([&] { cam.look_at({0, 0, -6}, {0, 0, 0}, {0, nan, 0}); }, "up", "finite");
}

// --- Renders: left against right ---

/// An asymmetric volume (a bright corner blob on a ramp along x) and its mirror image in x.
std::pair<volren::Volume, volren::Volume> asymmetric_and_mirrored() {
  const std::size_t nx = 12, ny = 9, nz = 7;
  std::vector<float> a(nx * ny * nz), m(nx * ny * nz);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double di = double(i) - 2.0, dj = double(j) - 6.0, dk = double(k) - 2.0;
        const float v = static_cast<float>(0.1 + 0.05 * i +
                                           2.0 * std::exp(-(di * di + dj * dj + dk * dk) / 4.0) +
                                           0.3 * ((i * 7 + j * 3 + k * 5) % 4));
        a[i + nx * (j + ny * k)] = v;
        m[(nx - 1 - i) + nx * (j + ny * k)] = v;
      }
  return {volren::Volume::from_vector({nx, ny, nz}, a),
          volren::Volume::from_vector({nx, ny, nz}, m)};
}

TEST(CameraViews, RightViewIsTheLeftViewOfTheMirroredVolume) {
  // Mirroring world x maps the left camera (eye -x, x^ = -z) onto the right camera (eye +x,
  // x^ = +z) with u -> -u: right(V_mirrored)(W-1-px, py) = left(V)(px, py).
  auto [volume, mirrored] = asymmetric_and_mirrored();
  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  options.threads = 2;
  volren::Renderer renderer(options);
  const int w = 40, h = 30;
  const auto render = [&](const volren::Volume& v, volren::CameraView view) {
    volren::Pass pass;
    pass.emission = v;
    pass.absorption = v;
    pass.element_size = {1.0f, 1.2f, 1.5f};
    volren::Camera cam;
    cam.set_view(view);
    return renderer.render(pass, cam, w, h);
  };
  const volren::Image left = render(volume, volren::CameraView::left);
  const volren::Image right = render(mirrored, volren::CameraView::right);
  const volren::Image right_of_volume = render(volume, volren::CameraView::right);
  (void)renderer.take_warnings();
  double max_diff = 0.0, asymmetry = 0.0, views_differ = 0.0, peak = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c) {
        const float l = left.pixel(x, y)[c];
        peak = std::max(peak, double(l));
        max_diff = std::max(max_diff, double(std::abs(l - right.pixel(w - 1 - x, y)[c])));
        asymmetry = std::max(asymmetry, double(std::abs(l - left.pixel(w - 1 - x, y)[c])));
        views_differ =
            std::max(views_differ, double(std::abs(l - right_of_volume.pixel(w - 1 - x, y)[c])));
      }
  ASSERT_GT(peak, 0.1);
  EXPECT_LT(max_diff, 1e-4 * peak);
  // The check can fail: the image is not its own mirror, and the volume's own right view is not
  // the mirrored left view.
  EXPECT_GT(asymmetry, 0.05 * peak);
  EXPECT_GT(views_differ, 0.05 * peak);
}

// --- Scene keys ---

volren::Scene scene_with_camera(const std::string& camera, const std::string& animation = "") {
  const std::string text =
      R"({"image": {"width": 4, "height": 3}, "camera": )" + camera +
      R"(, "volumes": {"c": {"constant": 1}}, "passes": [{"emission": "c", "absorption": "c"}])" +
      (animation.empty() ? "" : ", \"animation\": " + animation) + "}";
  return volren::parse_scene(text, ".");
}

void expect_scene_error(const std::string& camera, const std::string& key, const std::string& part,
                        const std::string& animation = "") {
  expect_error([&] { (void)scene_with_camera(camera, animation); }, key, part);
}

TEST(CameraSceneKeys, ViewAzimuthElevationAndLookAt) {
  for (const ViewCase& c : kViewCases) {
    const volren::Scene s = scene_with_camera(std::string(R"({"view": ")") + c.name + "\"}");
    expect_matrix_near(s.camera.rotation, c.rotation, 0.0, c.name);
  }
  const volren::Scene orbit =
      scene_with_camera(R"({"azimuth": 30, "elevation": 20, "distance": 4})");
  expect_matrix_near(orbit.camera.rotation, mul(ry(-30), rx(-20)), 1e-6, "orbit");
  EXPECT_EQ(orbit.camera.distance, 4.0f);
  const volren::Scene el_only = scene_with_camera(R"({"elevation": -30})");
  expect_matrix_near(el_only.camera.rotation, rx(30), 1e-6, "elevation only");

  const volren::Scene look =
      scene_with_camera(R"({"look_at": {"eye": [3, -2, 5], "up": [0, 0, 1]}, "focal_length": 2})");
  EXPECT_NEAR(look.camera.distance, std::sqrt(38.0), 1e-5);
  EXPECT_NEAR(look.camera.eye().x, 3.0, 1e-5);
  EXPECT_NEAR(look.camera.eye().y, -2.0, 1e-5);
  EXPECT_NEAR(look.camera.eye().z, 5.0, 1e-5);
  EXPECT_LT(project(look.camera, {0, 0, 0.3}).v, 0.0);  // +z is up in its image
}

TEST(CameraSceneKeys, OneOrientationOnly) {
  expect_scene_error(R"({"rotate": [[0, 90, 0]], "view": "left"})", "camera.view", "not both");
  expect_scene_error(R"({"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "azimuth": 3})",
                     "camera.azimuth", "\"rotation\" and \"azimuth\"/\"elevation\"");
  expect_scene_error(R"({"view": "top", "elevation": 3})", "camera.elevation", "not both");
  expect_scene_error(R"({"look_at": {"eye": [0, 0, -6]}, "view": "top"})", "camera.look_at",
                     "\"view\" and \"look_at\"");
  expect_scene_error(R"({"rotate": [], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})",
                     "camera.rotation", "not both");
  expect_scene_error(R"({"look_at": {"eye": [0, 0, -6]}, "distance": 6})", "camera.distance",
                     "sets the distance");
}

TEST(CameraSceneKeys, BadValuesNameTheirKeys) {
  expect_scene_error(R"({"view": "side"})", "camera.view", "must be one of front, back");
  expect_scene_error(R"({"view": 3})", "camera.view", "string");
  expect_scene_error(R"({"elevation": 120})", "camera.elevation", "[-90, 90]");
  expect_scene_error(R"({"azimuth": "east"})", "camera.azimuth", "number");
  expect_scene_error(R"({"look_at": {"target": [0, 0, 0]}})", "camera.look_at.eye", "missing");
  expect_scene_error(R"({"look_at": {"eye": [0, 0, -6], "focus": 1}})", "camera.look_at.focus", "");
  expect_scene_error(R"({"look_at": {"eye": [0, 0, -6], "up": [0, 0, 1]}})", "camera.look_at.up",
                     "parallel");
  expect_scene_error(R"({"look_at": {"eye": [0, 0, -6], "target": [1, 1, 0]}})",
                     "camera.look_at.target", "through the box centre");
  expect_scene_error(R"({"look_at": {"eye": [0, 0, 0]}})", "camera.look_at.eye", "box centre");
}

TEST(CameraSceneKeys, CameraKeyframesTakeTheSameKeys) {
  const volren::Scene s =
      scene_with_camera(R"({"view": "front"})",
                        R"({"frames": 5, "camera_keyframes": [{"frame": 0, "view": "front"},
          {"frame": 2, "azimuth": 60}, {"frame": 4, "look_at": {"eye": [0, -3, 0], "up": [0, 0, 1]}}]})");
  const volren::CameraAnimation& cam = s.animation->camera;
  ASSERT_EQ(cam.rotation.size(), 3u);
  expect_matrix_near(cam.rotation[0].value, M3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, 0.0, "key 0");
  expect_matrix_near(cam.rotation[1].value, ry(-60), 1e-6, "key 1");
  // Eye at -y (the top), +z shown upwards: x^ = +x, y^ = -z, z^ = +y.
  expect_matrix_near(cam.rotation[2].value, M3{{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}, 1e-6, "key 2");
  ASSERT_EQ(cam.distance.size(), 1u);
  EXPECT_EQ(cam.distance[0].frame, 4);
  EXPECT_FLOAT_EQ(cam.distance[0].value, 3.0f);
  // Halfway between the keys at frames 0 and 2: 30 degrees of azimuth (slerp).
  const volren::Camera at1 = volren::animate_camera(s.camera, *s.animation, 1);
  expect_matrix_near(at1.rotation, ry(-30), 1e-5, "frame 1");

  expect_scene_error(
      R"({})", "animation.camera_keyframes[0].view", "not both",
      R"({"frames": 2, "camera_keyframes": [{"frame": 0, "rotate": [], "view": "top"}]})");
  expect_scene_error(R"({})", "animation.camera_keyframes[0].distance", "sets the distance",
                     R"({"frames": 2, "camera_keyframes": [{"frame": 0, "distance": 2,
                         "look_at": {"eye": [1, 0, 0]}}]})");
  expect_scene_error(R"({})", "animation.camera_keyframes[0].elevation", "[-90, 90]",
                     R"({"frames": 2, "camera_keyframes": [{"frame": 0, "elevation": 91}]})");
}

TEST(CameraSceneKeys, WriterWritesTheRotationAndReadsBack) {
  const volren::Scene s = scene_with_camera(R"({"azimuth": 30, "elevation": 20})");
  const std::string text = volren::scene_to_json(s);
  EXPECT_NE(text.find("\"rotation\""), std::string::npos) << text;
  EXPECT_EQ(text.find("\"azimuth\""), std::string::npos) << text;
  const volren::Scene back = volren::parse_scene(text, ".");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(back.camera.rotation.m[i][j], s.camera.rotation.m[i][j]);
}

}  // namespace
