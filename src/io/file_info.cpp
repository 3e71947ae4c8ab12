// `volren info`: what a volume file holds and how to pick each part, as text or as the JSON
// object docs/formats.md documents. Every front end that describes files calls this.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "volren/error.hpp"
#include "volren/formats.hpp"

namespace volren {

namespace fs = std::filesystem;
using nlohmann::json;

const char* to_string(SpacingSource source) noexcept {
  switch (source) {
    case SpacingSource::file:
      return "file";
    case SpacingSource::assumed:
      return "assumed";
    case SpacingSource::none:
      return "none";
  }
  return "none";
}

namespace {

using Format = VolumeFileFormat;

/// The format `volren info` reads: by name, and a folder is one of TIFF slices.
Format format_of(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return Format::tiff;
  const Format f = volume_file_format(path);
  return f == Format::raw ? Format::unknown : f;  // raw files record no dims or type
}

const char* format_key(Format f) {
  switch (f) {
    case Format::hdf5:
      return "hdf5";
    case Format::tiff:
      return "tiff";
    case Format::nrrd:
      return "nrrd";
    default:
      return "nifti";
  }
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Value range of the samples as stored (integers for uint8/uint16, not normalized); NaN and Inf
// are left out and counted.
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  std::size_t nonfinite = 0;
  bool empty() const { return !(lo <= hi); }
};

Range range_of(const Volume& v) {
  Range r;
  const auto scan = [&](auto span) {
    for (auto x : span) {
      const double d = static_cast<double>(x);
      if (!std::isfinite(d)) {
        ++r.nonfinite;
        continue;
      }
      r.lo = std::min(r.lo, d);
      r.hi = std::max(r.hi, d);
    }
  };
  switch (v.type()) {
    case SampleType::float32:
      scan(v.view<float>());
      break;
    case SampleType::uint16:
      scan(v.view<std::uint16_t>());
      break;
    case SampleType::uint8:
      scan(v.view<std::uint8_t>());
      break;
  }
  return r;
}

// Appends `item` to a `separator`-separated list.
void append(std::string& list, const char* separator, const std::string& item) {
  if (!list.empty()) list += separator;
  list += item;
}

std::string range_text(std::size_t n) { return n == 1 ? "0" : "0.." + std::to_string(n - 1); }

// The scene-file keys that pick each part of the file, as a scene file writes them.
struct PickKey {
  std::string key;
  std::vector<std::size_t> counts;  // one per entry ("index" may have several)
  std::string scene;                // "\"channel\": 0..1"
};

std::vector<PickKey> pick_keys(const FileLayout& layout) {
  std::vector<PickKey> keys;
  if (layout.channels > 1) {
    keys.push_back({"channel", {layout.channels}, "\"channel\": " + range_text(layout.channels)});
  }
  if (layout.times > 1) {
    keys.push_back({"time", {layout.times}, "\"time\": " + range_text(layout.times)});
  }
  if (!layout.extra_axes.empty()) {
    std::string list;
    for (std::size_t n : layout.extra_axes) append(list, ", ", range_text(n));
    keys.push_back({"index", layout.extra_axes, "\"index\": [" + list + "]"});
  }
  return keys;
}

std::string picked_text(const VolumePick& p) {
  std::string t;
  const auto add = [&](const std::string& s) { append(t, ", ", s); };
  if (p.channel) add("channel " + std::to_string(*p.channel));
  if (p.time) add("time " + std::to_string(*p.time));
  if (p.index) {
    std::string list;
    for (std::size_t i : *p.index) append(list, ", ", std::to_string(i));
    add("index [" + list + "]");
  }
  return t;
}

std::string shape_text(const FileLayout& layout) {
  std::string sizes, names;
  for (const auto& [name, n] : layout.shape) {
    append(sizes, " x ", std::to_string(n));
    append(names, ", ", name);
  }
  return sizes + " (" + names + ")";
}

// "0.5 0.5 (x, y; resolution tags) 0.5 (z; assumed: no z spacing in the file; z = x)", and the
// values in the file's own unit where they differ.
std::string spacing_text(const LoadedVolume& v) {
  const float values[3] = {v.spacing.x, v.spacing.y, v.spacing.z};
  const float file_values[3] = {v.file_spacing.x, v.file_spacing.y, v.file_spacing.z};
  const char* axes[3] = {"x", "y", "z"};
  std::string out = "spacing";
  for (int a = 0; a < 3;) {
    int b = a;
    while (b + 1 < 3 && v.spacing_source[b + 1] == v.spacing_source[a]) ++b;
    std::string names;
    for (int i = a; i <= b; ++i) {
      out += ' ';
      out += number(values[i]);
      append(names, ", ", axes[i]);
    }
    const SpacingSource s = v.spacing_source[a];
    out += " (" + names + "; " +
           (s == SpacingSource::file      ? v.spacing_origin
            : s == SpacingSource::assumed ? "assumed: " + v.spacing_note
                                          : std::string("not in the file")) +
           ")";
    a = b + 1;
  }
  const bool differs = v.file_spacing.x != v.spacing.x || v.file_spacing.y != v.spacing.y ||
                       v.file_spacing.z != v.spacing.z;
  if (!v.file_unit.empty() && (differs || (v.file_unit != "um" && v.file_unit != "micron"))) {
    out += ", in the file " + number(file_values[0]) + " " + number(file_values[1]) + " " +
           number(file_values[2]) + " " + v.file_unit;
  }
  return out;
}

std::string volume_text(const LoadedVolume& v) {
  const Dims d = v.volume.dims();
  std::string type = v.stored_type;
  if (type != to_string(v.volume.type())) {
    type += " (read as " + std::string(to_string(v.volume.type())) + ")";
  }
  const Range r = range_of(v.volume);
  std::string range =
      r.empty() ? "range none" : "range [" + number(r.lo) + ", " + number(r.hi) + "]";
  if (r.nonfinite > 0) range += ", " + std::to_string(r.nonfinite) + " NaN/Inf samples";
  const Window w = v.volume.auto_window();
  return "dims " + std::to_string(d.x) + " x " + std::to_string(d.y) + " x " + std::to_string(d.z) +
         " (x, y, z), " + type + ", " + spacing_text(v) + ", " + range + ", auto window [" +
         number(w.lo) + ", " + number(w.hi) + "]";
}

json volume_json(const LoadedVolume& v) {
  const FileLayout& l = v.layout;
  json o = json::object();
  o["kind"] = l.kind;
  json shape = json::array();
  for (const auto& [name, n] : l.shape) shape.push_back({{"axis", name}, {"size", n}});
  o["shape"] = shape;
  o["channels"] = l.channels;
  o["times"] = l.times;
  o["samples_per_pixel"] = l.samples_per_pixel;
  o["extra_axes"] = l.extra_axes;
  o["pages"] = l.pages;
  o["slice_files"] = l.slice_files;
  json picks = json::array();
  for (const PickKey& k : pick_keys(l)) {
    picks.push_back({{"key", k.key}, {"counts", k.counts}, {"scene", k.scene}});
  }
  o["picks"] = picks;
  json read = json::object();
  if (l.picked.channel) read["channel"] = *l.picked.channel;
  if (l.picked.time) read["time"] = *l.picked.time;
  if (l.picked.index) read["index"] = *l.picked.index;
  o["read"] = read;
  const Dims d = v.volume.dims();
  o["dims"] = {d.x, d.y, d.z};
  o["stored_type"] = v.stored_type;
  o["type"] = to_string(v.volume.type());
  o["spacing"] = {v.spacing.x, v.spacing.y, v.spacing.z};
  o["spacing_source"] = {to_string(v.spacing_source[0]), to_string(v.spacing_source[1]),
                         to_string(v.spacing_source[2])};
  o["spacing_note"] = v.spacing_note;
  o["spacing_origin"] = v.spacing_origin;
  o["file_spacing"] = {v.file_spacing.x, v.file_spacing.y, v.file_spacing.z};
  o["file_unit"] = v.file_unit;
  const Range r = range_of(v.volume);
  o["range"] = r.empty() ? json(nullptr) : json{r.lo, r.hi};
  const Window w = v.volume.auto_window();
  o["auto_window"] = {w.lo, w.hi};
  o["nonfinite"] = r.nonfinite;
  o["notes"] = v.notes;
  return o;
}

// The layout line(s) of a file holding more than one volume: its shape and the keys to pick.
std::string layout_lines(const LoadedVolume& v, const std::string& indent) {
  const FileLayout& l = v.layout;
  std::string out;
  const std::vector<PickKey> keys = pick_keys(l);
  if (!l.slice_files.empty()) {
    out += indent + std::to_string(l.slice_files.size()) + " slice files, " +
           fs::path(l.slice_files.front()).filename().string() + " .. " +
           fs::path(l.slice_files.back()).filename().string() + "\n";
  }
  if (!keys.empty()) {
    out += indent + "shape " + shape_text(l);
    if (l.samples_per_pixel > 1) {
      out += ", " + std::to_string(l.samples_per_pixel) + " samples per pixel";
    }
    out += "; pick with";
    std::string list;
    for (const PickKey& k : keys) append(list, ", ", k.scene);
    out += " " + list;
    out += "\n";
  }
  return out;
}

}  // namespace

VolumeFileFormat volume_file_format(const fs::path& path) {
  std::string p = path.string();
  for (char& c : p) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto ends_with = [&p](std::string_view suffix) {
    return p.size() >= suffix.size() &&
           p.compare(p.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  const auto any_of = [&](std::initializer_list<std::string_view> suffixes) {
    return std::any_of(suffixes.begin(), suffixes.end(), ends_with);
  };
  if (any_of({".h5", ".hdf5", ".he5", ".hdf"})) return VolumeFileFormat::hdf5;
  if (any_of({".tif", ".tiff"})) return VolumeFileFormat::tiff;
  if (any_of({".nrrd", ".nhdr"})) return VolumeFileFormat::nrrd;
  if (any_of({".nii", ".nii.gz", ".hdr"})) return VolumeFileFormat::nifti;
  if (ends_with(".raw")) return VolumeFileFormat::raw;
  return VolumeFileFormat::unknown;
}

std::string describe_volume_file(const fs::path& path, const std::string& dataset, bool as_json,
                                 std::vector<std::string>& warnings) {
  const Format format = format_of(path);
  const std::string file = path.string();
  if (format != Format::hdf5 && !dataset.empty()) {
    throw Error(ErrorCategory::invalid_argument, "--dataset",
                "only HDF5 files have datasets; " + file + " is not one");
  }
  std::error_code ec;
  const bool pattern =
      path.filename().string().find_first_of("*?[") != std::string::npos && !fs::exists(path, ec);
  if (format == Format::unknown || (pattern && format != Format::tiff)) {
    throw Error(ErrorCategory::invalid_argument, file,
                "unknown file type; expected .h5/.hdf5, .tif/.tiff (or a folder or pattern of "
                ".tif slices), .nrrd/.nhdr or .nii/.nii.gz/.hdr");
  }
  VolumePick first;
  first.first_when_unset = true;
  const auto keep_warnings = [&](const LoadedVolume& v) {
    warnings.insert(warnings.end(), v.warnings.begin(), v.warnings.end());
  };
  json report = json::object();
  report["file"] = file;
  report["format"] = format_key(format);
  json volumes = json::array();
  std::string text;
  if (format == Format::hdf5) {
    const std::vector<std::string> names =
        dataset.empty() ? list_hdf5_datasets(path) : std::vector<std::string>{dataset};
    text = file + ": HDF5, " + std::to_string(names.size()) +
           (names.size() == 1 ? " dataset" : " datasets") + "\n";
    for (const std::string& name : names) {
      try {
        const LoadedVolume v = read_hdf5(path, name, first);
        keep_warnings(v);
        json o = volume_json(v);
        o["dataset"] = name;
        volumes.push_back(o);
        const std::string lines = layout_lines(v, "    ");
        if (lines.empty()) {
          text += "  " + name + ": " + volume_text(v) + "\n";
        } else {
          text += "  " + name + ":\n" + lines + "    " + picked_text(v.layout.picked) + ": " +
                  volume_text(v) + "\n";
        }
      } catch (const Error& e) {
        // A file may hold tables or strings next to its volumes: list them too.
        if (!dataset.empty() || e.category() != ErrorCategory::unsupported) throw;
        volumes.push_back({{"dataset", name}, {"error", e.what()}});
        text += "  " + name + ": not a volume (" + e.what() + ")\n";
      }
    }
  } else {
    const LoadedVolume v = format == Format::tiff   ? read_tiff_stack(path, first)
                           : format == Format::nrrd ? read_nrrd(path)
                                                    : read_nifti(path, first);
    keep_warnings(v);
    volumes.push_back(volume_json(v));
    const std::string lines = layout_lines(v, "  ");
    const std::string picked = picked_text(v.layout.picked);
    text = file + ": " + v.layout.kind + "\n" + lines + "  " +
           (lines.empty() || picked.empty() ? "" : picked + ": ") + volume_text(v) + "\n";
    for (const std::string& n : v.notes) text += "  note: " + n + "\n";
  }
  report["volumes"] = volumes;
  return as_json ? report.dump(2) + "\n" : text;
}

}  // namespace volren
