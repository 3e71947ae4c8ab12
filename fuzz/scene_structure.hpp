// The knobs of fuzz_scene_structure: byte i of an input sets knob i, the bytes after the knobs
// are material for strings. Shared by the target and by make_seeds, which writes its seeds.
#pragma once

#include <cstddef>

namespace volren::fuzz {

enum Knob : std::size_t {
  kLightsLog2,      ///< 2^(b % 17) - 1 scene lights (up to 65535)
  kVolumesLog2,     ///< 2^(b % 15) - 1 constant volumes besides the fixtures
  kPassesLog2,      ///< 2^(b % 9) passes (fewer when there are many lights)
  kMaskDepth,       ///< b nested inline union operations in the mask "d"
  kMaskChainLog2,   ///< 2^(b % 16) - 1 masks "m0", "m1", ..., each using the next by name
  kVariantDepth,    ///< b more "image" objects nested in the variant patch "deep"
  kArrayDepth,      ///< 4 b arrays nested under the unknown key "x"
  kStringLog2,      ///< the special string: 2^(b % 23) - 1 pieces, at most 4 MiB of JSON
  kStringKind,      ///< b % 4: letters; material bytes (raw); ESC sequences; \u escapes of C1, DEL
  kStringPlace,     ///< b % 9: nowhere, volume name, emission reference, unknown key, raw file
                    ///< name, backend, variant name, HDF5 dataset, mask name
  kDuplicateDepth,  ///< b > 0: the key "a" twice in an object nested b levels under "dup"
  kFlags,           ///< bits, below
  kKnobs
};

enum Place : unsigned {
  kNowhere,
  kVolumeName,
  kEmissionReference,
  kUnknownKey,
  kRawFileName,
  kBackend,
  kVariantName,
  kDataset,
  kMaskName,
  kPlaces
};

enum Flag : unsigned {
  kAllowNonfinite = 1,  ///< passes say "allow_nonfinite": true
  kNanEmission = 2,     ///< the first pass's emission has a NaN voxel
  kGradient = 4,        ///< the first pass has a precomputed gradient with a NaN voxel
  kTurnedMirror = 8,    ///< a mirrored camera and an animation that turns it
  kStereo = 16,         ///< "stereo"
  kNanMask = 32,        ///< the first pass's mask thresholds a volume with a NaN voxel
  kRender = 64,         ///< a scene that builds is rendered (when small)
};

}  // namespace volren::fuzz
