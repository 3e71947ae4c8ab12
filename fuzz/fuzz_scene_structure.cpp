// libFuzzer target: scene files built from the input's structure rather than mutated as text --
// deep nesting (JSON, inline masks, masks using each other by name, variant patches), many
// objects (lights, volumes, passes), long strings, control characters and bytes that are not
// UTF-8 in values and keys, duplicate keys -- through SceneFile (parse, backend, each variant,
// scene), the writer and, for small scenes, a tiny CPU render.
//
// The first kKnobs bytes of an input choose the structure (scene_structure.hpp; make_seeds
// writes the seeds of fuzz/corpus/scene_structure/), the rest is material for strings.
// Invariants beyond "no crash": only volren::Error escapes; every error message is at most
// 16 KiB, well-formed UTF-8 and free of control characters; a document whose arrays and objects
// nest deeper than 64 levels is never accepted, and one that nests less is never rejected for
// its nesting.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "scene_structure.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace {

using namespace volren::fuzz;

constexpr std::size_t kMaxMessageBytes = 16 * 1024;
constexpr std::size_t kMaxNesting = 64;           // docs/parameters.md, "Limits of scene files"
constexpr std::size_t kMaxStringBytes = 4 << 20;  // of the special string's JSON text

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  unsigned knob(Knob k) const { return k < size_ ? data_[k] : 0u; }
  std::string_view material() const {
    return size_ > kKnobs
               ? std::string_view(reinterpret_cast<const char*>(data_) + kKnobs, size_ - kKnobs)
               : std::string_view();
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

std::string repeat(std::string_view s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

std::size_t pow2_minus_1(unsigned log2) { return (std::size_t{1} << log2) - 1; }

/// The JSON text (quoted) of the special string.
std::string special_string(const Input& in) {
  static constexpr const char* kC1[] = {"\\u007f", "\\u009b",        "\\u0085", "\\u2028",
                                        "\\u00e9", "\\ud83d\\ude00", "\\u0000"};
  const std::size_t pieces = pow2_minus_1(in.knob(kStringLog2) % 23);
  const unsigned kind = in.knob(kStringKind) % 4;
  const std::string_view m = in.material();
  std::string out = "\"";
  for (std::size_t i = 0; i < pieces && out.size() < kMaxStringBytes; ++i) {
    const auto c = static_cast<unsigned char>(m.empty() ? 'a' + i % 26 : m[i % m.size()]);
    switch (kind) {
      case 0:
        out += static_cast<char>('a' + c % 26);
        break;
      case 1:  // the byte itself: controls escaped as JSON requires, anything else raw
        if (c == '"' || c == '\\') {
          out += '\\';
          out += static_cast<char>(c);
        } else if (c < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
          out += buffer;
        } else {
          out += static_cast<char>(c);
        }
        break;
      case 2:
        out += "\\u001b[" + std::to_string(c % 50) + "m";
        break;
      default:
        out += kC1[c % (sizeof kC1 / sizeof kC1[0])];
        break;
    }
  }
  return out + "\"";
}

constexpr const char* kHalfSpace = R"({"half_space": {"axis": "x"}})";

std::string scene_text(const Input& in) {
  const std::string special = special_string(in);
  const unsigned place = in.knob(kStringPlace) % kPlaces;
  const unsigned flags = in.knob(kFlags);
  const std::size_t lights = pow2_minus_1(in.knob(kLightsLog2) % 17);
  const std::size_t volumes = pow2_minus_1(in.knob(kVolumesLog2) % 15);
  // Every pass holds its own copy of the lights: at most 2^18 in all.
  const std::size_t passes =
      std::max<std::size_t>(1, std::min<std::size_t>(std::size_t{1} << (in.knob(kPassesLog2) % 9),
                                                     (std::size_t{1} << 18) / (lights + 1)));
  const std::size_t mask_depth = in.knob(kMaskDepth);
  const std::size_t chain = pow2_minus_1(in.knob(kMaskChainLog2) % 16);

  std::string t = R"({"image": {"width": 3, "height": 2}, "backend": )";
  t += place == kBackend ? special : "\"cpu\"";
  if (flags & kTurnedMirror) {
    t += R"(, "camera": {"rotation": [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]})";
    t += R"(, "animation": {"frames": 2, "rotate_per_frame": [0, 1, 0]})";
  }
  if (flags & kStereo) t += R"(, "stereo": {"mode": "anaglyph"})";
  if (lights > 0) {
    t += R"(, "lights": [)";
    for (std::size_t i = 0; i < lights; ++i) {
      t += (i > 0 ? ", " : "") + std::string(R"({"position": [)") + std::to_string(i) + ", 1, 2]}";
    }
    t += "]";
  }

  t += R"(, "volumes": {"v": {"constant": 0.5}, "hg": {"henyey_greenstein": {"size": 4}},
    "f": {"raw": "f32_2x2x2.raw", "dims": [2, 2, 2], "type": "float32"},
    "n": {"raw": "nan_2x1x1.raw", "dims": [2, 1, 1], "type": "float32"})";
  for (std::size_t i = 0; i < volumes; ++i)
    t += R"(, "c)" + std::to_string(i) + R"(": {"constant": 1})";
  if (place == kVolumeName) t += ", " + special + R"(: {"constant": 0.25})";
  if (place == kRawFileName)
    t += R"(, "file": {"raw": )" + special + R"(, "dims": [1, 1, 1], "type": "uint8"})";
  if (place == kDataset) t += R"(, "h5": {"hdf5": "v.h5", "dataset": )" + special + "}";
  t += "}";

  std::string mask;  // what the first pass uses
  std::string masks;
  for (std::size_t i = 0; i < chain; ++i) {
    masks += (i > 0 ? ", \"m" : "\"m") + std::to_string(i) + R"(": {"intersect": ["m)" +
             std::to_string(i + 1) + "\", " + kHalfSpace + "]}";
  }
  if (chain > 0) {
    masks += ", \"m" + std::to_string(chain) + "\": " + kHalfSpace;
    mask = "\"m0\"";
  }
  if (mask_depth > 0) {
    masks += std::string(masks.empty() ? "" : ", ") +
             "\"d\": " + repeat(std::string(R"({"union": [)") + kHalfSpace + ", ", mask_depth) +
             kHalfSpace + repeat("]}", mask_depth);
    mask = "\"d\"";
  }
  if (place == kMaskName) {
    masks += (masks.empty() ? "" : ", ") + special + ": " + kHalfSpace;
    mask = special;
  }
  if (flags & kNanMask) {
    masks += std::string(masks.empty() ? "" : ", ") + R"("t": {"threshold": {"volume": "n"}})";
    mask = "\"t\"";
  }
  if (!masks.empty()) t += R"(, "masks": {)" + masks + "}";

  t += R"(, "passes": [)";
  for (std::size_t i = 0; i < passes; ++i) {
    const bool first = i == 0;
    t += first ? "{" : ", {";
    t += R"("emission": )";
    t += first && place == kEmissionReference ? special
         : first && (flags & kNanEmission)    ? "\"n\""
                                              : "\"v\"";
    t += R"(, "absorption": "v", "illumination": "hg")";
    if (first && !mask.empty()) t += R"(, "mask": {"mask": )" + mask + "}";
    if (first && (flags & kGradient)) t += R"(, "gradient": {"x": "v", "y": "n", "z": "f"})";
    if (flags & kAllowNonfinite) t += R"(, "allow_nonfinite": true)";
    t += "}";
  }
  t += "]";

  const std::size_t variant_depth = in.knob(kVariantDepth);
  t += R"(, "variants": {"small": {"image": {"width": 2}}, )";
  t += (place == kVariantName ? special : std::string("\"deep\"")) + ": " +
       repeat(R"({"image": )", variant_depth + 1) + R"({"width": 1})" +
       repeat("}", variant_depth + 1);
  t += "}";

  if (const std::size_t d = 4 * std::size_t{in.knob(kArrayDepth)}; d > 0) {
    t += R"(, "x": )" + repeat("[", d) + repeat("]", d);
  }
  if (place == kUnknownKey) t += ", " + special + ": 1";
  if (const std::size_t d = in.knob(kDuplicateDepth); d > 0) {
    t += R"(, "dup": )" + repeat(R"({"k": )", d - 1) + R"({"a": 1, "a": 2})" + repeat("}", d - 1);
  }
  return t + "}";
}

/// How deep arrays and objects nest in `text` (strings skipped).
std::size_t nesting(std::string_view text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

/// Well-formed UTF-8 without C0 controls, DEL or C1 controls: what a terminal shows as text.
bool printable(std::string_view s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (b < 0x20 || b == 0x7F) return false;
    if (b < 0x80) continue;
    const std::size_t n = b >= 0xF5 ? 0 : b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : b >= 0xC2 ? 2 : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (std::size_t k = 1; k < n; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    }
    if (b == 0xC2 && static_cast<unsigned char>(s[i + 1]) <= 0x9F) return false;
    i += n - 1;
  }
  return true;
}

/// FUZZ_VERBOSE=1 prints each scene's start and its errors (to see what a seed builds).
bool verbose() {
  static const bool on = std::getenv("FUZZ_VERBOSE") != nullptr;
  return on;
}

void check_message(const volren::Error& e, std::size_t depth) {
  const std::string what = e.what();
  if (verbose()) std::fprintf(stderr, "  error: %.300s\n", what.c_str());
  if (what.size() > kMaxMessageBytes) {
    std::fprintf(stderr, "%zu bytes: %.300s...\n", what.size(), what.c_str());
    invariant_failed("an error message is longer than 16 KiB");
  }
  if (!printable(what)) {
    std::fprintf(stderr, "%.2000s\n", what.c_str());
    invariant_failed("an error message holds a control character or bytes that are not UTF-8");
  }
  // The rule of a nesting error (src/io/scene.cpp); no other rule starts so.
  const bool nesting_error = e.rule().rfind("is nested ", 0) == 0 &&
                             e.rule().find(" levels deep; arrays and objects") != std::string::npos;
  if (depth <= kMaxNesting && nesting_error) {
    std::fprintf(stderr, "nesting %zu: %.2000s\n", depth, what.c_str());
    invariant_failed("a document that nests at most 64 levels was rejected for its nesting");
  }
}

/// Runs `f`; a volren::Error is checked, anything else escapes to libFuzzer.
template <class F>
bool checked(std::size_t depth, F&& f) {
  try {
    f();
    return true;
  } catch (const volren::Error& e) {
    check_message(e, depth);
    return false;
  }
}

std::size_t light_count(const volren::Scene& s) {
  std::size_t n = 0;
  for (const volren::Pass& p : s.passes) n += p.lights.size();
  return n;
}

void use(const volren::Scene& s, bool render, std::size_t depth) {
  (void)checked(depth, [&] { (void)volren::scene_to_json(s); });
  if (!render || s.passes.size() > 4 || light_count(s) > 16) return;
  checked(depth, [&] {
    volren::RendererOptions options;
    options.backend = volren::Backend::cpu;
    options.threads = 1;
    volren::Renderer renderer(options);
    (void)renderer.render(s.passes, s.camera, 2, 2);
  });
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  initialize();
  const float f32[8] = {0.0f, 0.5f, 1.0f, 2.0f, 0.25f, 0.75f, 1.5f, 3.0f};
  write_file("f32_2x2x2.raw", f32, sizeof f32);
  const float nan[2] = {1.0f, NAN};
  write_file("nan_2x1x1.raw", nan, sizeof nan);
  if (volren::have_hdf5()) {
    const volren::Volume v = volren::Volume::from_vector<float>({2, 1, 1}, {1.0f, 2.0f});
    volren::write_hdf5(scratch_dir() / "v.h5", "/group/v", v);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Input in(data, size);
  const std::string text = scene_text(in);
  const std::size_t depth = nesting(text);
  const bool render = (in.knob(kFlags) & kRender) != 0;
  if (verbose())
    std::fprintf(stderr, "%zu bytes, nesting %zu: %.200s\n", text.size(), depth, text.c_str());
  checked(depth, [&] {
    const volren::SceneFile file = volren::SceneFile::parse(text, scratch_dir());
    if (depth > kMaxNesting) invariant_failed("a document nested deeper than 64 levels parsed");
    (void)checked(depth, [&] { (void)file.backend(); });
    // Each variant builds the whole scene again: a large one is built once.
    const std::vector<std::string> variants = file.variant_names();
    const std::size_t built = text.size() > (1 << 20) ? 0 : variants.size();
    for (std::size_t i = 0; i < built; ++i) {
      (void)checked(depth, [&] { use(file.scene(variants[i]), render, depth); });
    }
    (void)checked(depth, [&] { use(file.scene(), render, depth); });
  });
  return 0;
}
