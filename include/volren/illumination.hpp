// Illumination lookup tables (SPEC §7, paper §2.3.4, Eq. 5).
#pragma once

#include "volren/volume.hpp"

namespace volren {

/// Henyey-Greenstein phase function value (1/4pi)(1-g^2)/(1+g^2-2g cos theta)^{3/2}.
/// Where the denominator vanishes (|g| = 1, cos theta = +-1) the value is 0.
double henyey_greenstein_phase(double cos_theta, double g);

/// n x n x n float32 table with the reference implementation's layout and
/// angles: alpha = a*pi/n, beta = b*pi/n, gamma = c*pi/n, value at linear index
/// c*n^2 + a*n + b. Requires n >= 2 and g in [-1, 1].
Volume henyey_greenstein(int n, float g = 0.8f);

/// The physically consistent variant: alpha, beta measured from the normal,
/// gamma the azimuth between the projections, angles at texel centres
/// (a+0.5)*pi/n, cos theta = -(cos a cos b + sin a sin b cos g). Same layout.
Volume henyey_greenstein_physical(int n, float g = 0.8f);

}  // namespace volren
