// Umbrella header for the volren C++ API: every public header in include/volren/
// (tests/test_umbrella.cpp checks that none is missing).
#pragma once

#include "volren/animation.hpp"
#include "volren/camera.hpp"
#include "volren/config.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/illumination.hpp"
#include "volren/image.hpp"
#include "volren/image_ops.hpp"
#include "volren/io.hpp"
#include "volren/light.hpp"
#include "volren/limits.hpp"
#include "volren/math.hpp"
#include "volren/movie.hpp"
#include "volren/pass.hpp"
#include "volren/phantom.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/stereo.hpp"
#include "volren/volume.hpp"
#include "volren/volume_ops.hpp"
