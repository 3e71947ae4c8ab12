// volren_mex's volume commands: resize and grad (volren/volume_ops.hpp), the Henyey-Greenstein
// table (hg), the phantom and the camera rotation of a list of angles.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "mex.h"
#include "mex_args.hpp"
#include "mex_commands.hpp"
#include "volren/camera.hpp"
#include "volren/illumination.hpp"
#include "volren/phantom.hpp"
#include "volren/volume.hpp"
#include "volren/volume_ops.hpp"

namespace volren::mex {

// volren_mex('resize', data, [nx ny nz]) -> the array resampled to nx x ny x nz, of data's class
// (volren::resize: cell-centred linear, clamp to edge; integers rounded).
void cmd_resize(const Call& c) {
  c.inputs(2);
  c.outputs(1);
  const Volume v = borrow_array(c.at(0, "data"), "Data");
  c.plhs[0] = array_from_volume(volren::resize(v, dims_of(c.at(1, "newsize"), "newsize", 1e9)));
}

// volren_mex('grad', data [, elementSize]) -> [gx, gy, gz] single: the derivatives along x, y
// and z (dims 1, 2, 3) of volren::gradient. Without elementSize, what MATLAB's gradient(F)
// computes for unit spacing (its outputs 2, 1, 3, because gradient's first output runs along
// columns), as the original toolbox's Volume.grad does; with elementSize (x y z), in world
// units (SPEC §5), as on-the-fly gradients are taken.
void cmd_grad(const Call& c) {
  c.inputs(2);
  c.outputs(3);
  const volren::Volume data = borrow_array(c.at(0, "data"), "Data");
  const GradientVolumes g =
      c.nrhs >= 2
          ? volren::gradient(data, vec3(finite_values(c.at(1, "elementSize"), "elementSize", 3)))
          : volren::gradient(data);
  c.plhs[0] = array_from_volume(g.x);
  if (c.nlhs >= 2) c.plhs[1] = array_from_volume(g.y);
  if (c.nlhs >= 3) c.plhs[2] = array_from_volume(g.z);
}

// volren_mex('hg', n, g [, 'original' | 'physical']) -> n x n x n single (SPEC §7 layout:
// linear index c*n^2 + a*n + b is MATLAB's (b+1, a+1, c+1)).
void cmd_hg(const Call& c) {
  c.inputs(3);
  c.outputs(1);
  const double nd = scalar(c.at(0, "n"), "n");
  if (nd != std::floor(nd) || nd < -2147483647.0 || nd > 2147483647.0) {
    invalid("n", "must be an integer, got " + std::to_string(nd));
  }
  const double g = scalar(c.at(1, "g"), "g");
  const std::string convention =
      c.nrhs >= 3 ? text(c.at(2, "convention"), "convention") : std::string("original");
  if (convention != "original" && convention != "physical") {
    invalid("convention", "must be 'original' or 'physical', got '" + convention + "'");
  }
  const int n = static_cast<int>(nd);
  const float gf = static_cast<float>(g);
  c.plhs[0] =
      array_from_volume(convention == "original" ? volren::henyey_greenstein(n, gf)
                                                 : volren::henyey_greenstein_physical(n, gf));
}

// volren_mex('phantom', [nx ny nz], seed) -> [anatomy, expression, elementSizeXYZ]
void cmd_phantom(const Call& c) {
  c.inputs(2);
  c.outputs(3);
  volren::PhantomOptions options;
  options.dims = dims_of(c.at(0, "size"), "size", 1e6);
  if (c.nrhs >= 2) {
    const double seed = scalar(c.at(1, "seed"), "seed");
    if (seed < 0 || seed > 4294967295.0 || seed != std::floor(seed)) {
      invalid("seed", "must be an integer in [0, 2^32)");
    }
    options.seed = static_cast<std::uint32_t>(seed);
  }
  const volren::Phantom p = volren::make_phantom(options);
  c.plhs[0] = array_from_volume(p.anatomy);
  if (c.nlhs >= 2) c.plhs[1] = array_from_volume(p.expression);
  if (c.nlhs >= 3) {
    mxArray* s = mxCreateDoubleMatrix(1, 3, mxREAL);
    mxGetPr(s)[0] = p.element_size_um.x;
    mxGetPr(s)[1] = p.element_size_um.y;
    mxGetPr(s)[2] = p.element_size_um.z;
    c.plhs[2] = s;
  }
}

// volren_mex('rotation', angles) -> 3x3: the rotation the C++ API (and a scene file's
// camera.rotate list) makes of k x 3 angles [a b c] in degrees, each applied as
// Camera::rotate(a, b, c) -- in float, as scenes compute it (tests compare against scenes).
void cmd_rotation(const Call& c) {
  c.inputs(1);
  c.outputs(1);
  const mxArray* a = c.at(0, "angles");
  const std::vector<double> v = doubles(a, "angles");
  if (!v.empty() && mxGetN(a) != 3) invalid("angles", "must be k x 3");
  const std::size_t k = v.size() / 3;
  volren::Camera camera;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      if (!std::isfinite(v[i + j * k])) invalid("angles", "must be finite");
    }
    camera.rotate(v[i], v[i + k], v[i + 2 * k]);
  }
  mxArray* out = mxCreateDoubleMatrix(3, 3, mxREAL);
  double* o = mxGetPr(out);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) o[r + 3 * col] = camera.rotation.m[r][col];
  }
  c.plhs[0] = out;
}

}  // namespace volren::mex
