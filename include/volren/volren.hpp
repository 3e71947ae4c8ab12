// Umbrella header for the volren C++ API.
#pragma once

#include "volren/camera.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/image.hpp"
#include "volren/math.hpp"
#include "volren/pass.hpp"
#include "volren/phantom.hpp"
#include "volren/renderer.hpp"
#include "volren/volume.hpp"
