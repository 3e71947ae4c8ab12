// NPY files of rendered images: float32, shape (H, W, 4), C order (SPEC §14).
//
// Format: https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html -- magic
// "\x93NUMPY", version, little-endian header length, then a Python dict literal padded with
// spaces to a multiple of 64 bytes and ended by '\n'.
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "volren/error.hpp"
#include "volren/image_ops.hpp"
#include "volren/io.hpp"
#include "volren/limits.hpp"

namespace volren {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;

[[noreturn]] void bad_npy(const fs::path& path, const std::string& rule) {
  throw Error(ErrorCategory::io, path.string(), "not a float32 (H, W, 4) NPY image: " + rule);
}

// The header dict as written by numpy: {'descr': '<f4', 'fortran_order': False,
// 'shape': (H, W, 4), }. Values are kept as their literal text, tuples as a list of items.
struct HeaderValue {
  std::string text;
  std::vector<std::string> items;  // tuple items
  bool is_tuple = false;
};

class HeaderParser {
 public:
  HeaderParser(const std::string& text, const fs::path& path) : s_(text), path_(path) {}

  std::map<std::string, HeaderValue> parse() {
    std::map<std::string, HeaderValue> dict;
    expect('{');
    while (true) {
      skip_space();
      if (peek() == '}') break;
      const std::string key = quoted();
      expect(':');
      dict[key] = value();
      skip_space();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() != '}') bad_npy(path_, "malformed header dict");
    }
    ++pos_;
    return dict;
  }

 private:
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) bad_npy(path_, std::string("malformed header dict (expected '") + c + "')");
    ++pos_;
  }
  std::string quoted() {
    skip_space();
    const char q = peek();
    if (q != '\'' && q != '"') bad_npy(path_, "malformed header dict (expected a string)");
    const std::size_t end = s_.find(q, pos_ + 1);
    if (end == std::string::npos) bad_npy(path_, "malformed header dict (unterminated string)");
    std::string out = s_.substr(pos_ + 1, end - pos_ - 1);
    pos_ = end + 1;
    return out;
  }
  std::string bare() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                s_[pos_] == '_' || s_[pos_] == '-')) {
      ++pos_;
    }
    if (start == pos_) bad_npy(path_, "malformed header dict (expected a value)");
    return s_.substr(start, pos_ - start);
  }
  HeaderValue value() {
    skip_space();
    HeaderValue v;
    if (peek() == '\'' || peek() == '"') {
      v.text = quoted();
    } else if (peek() == '(') {
      ++pos_;
      v.is_tuple = true;
      while (true) {
        skip_space();
        if (peek() == ')') break;
        v.items.push_back(bare());
        skip_space();
        if (peek() == ',') {
          ++pos_;
        } else if (peek() != ')') {
          bad_npy(path_, "malformed shape tuple");
        }
      }
      ++pos_;
    } else {
      v.text = bare();
    }
    return v;
  }

  const std::string& s_;
  const fs::path& path_;
  std::size_t pos_ = 0;
};

std::uint64_t parse_extent(const std::string& item, const fs::path& path) {
  if (item.empty() || item.size() > 12) bad_npy(path, "bad shape entry '" + item + "'");
  std::uint64_t v = 0;
  for (char c : item) {
    if (c < '0' || c > '9') bad_npy(path, "bad shape entry '" + item + "'");
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return v;
}

}  // namespace

void write_npy(const fs::path& path, const Image& image) {
  validate_image(image);
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(image.height) + ", " + std::to_string(image.width) +
                       ", 4), }";
  // Pad so that magic + version + length + header is a multiple of 64, ending in '\n'.
  const std::size_t preamble = kMagicSize + 2 + 2;
  const std::size_t total = (preamble + header.size() + 1 + 63) / 64 * 64;
  header.append(total - preamble - header.size() - 1, ' ');
  header.push_back('\n');

  std::string head(kMagic, kMagicSize);
  head.push_back('\x01');
  head.push_back('\x00');
  head.push_back(static_cast<char>(header.size() & 0xff));
  head.push_back(static_cast<char>((header.size() >> 8) & 0xff));
  head += header;

  io_detail::AtomicFile file(path);
  file.write(head.data(), head.size());
  if constexpr (std::endian::native == std::endian::little) {
    file.write(image.rgba.data(), image.rgba.size() * sizeof(float));
  } else {
    std::vector<float> swapped = image.rgba;
    io_detail::swap_bytes(swapped.data(), swapped.size(), sizeof(float));
    file.write(swapped.data(), swapped.size() * sizeof(float));
  }
  file.commit();
}

Image read_npy(const fs::path& path) {
  io_detail::require_readable_file(path);
  std::error_code ec;
  const std::uintmax_t file_size = fs::file_size(path, ec);
  if (ec) throw Error(ErrorCategory::io, path.string(), "cannot get size (" + ec.message() + ")");

  errno = 0;
  std::FILE* f = std::fopen(path.string().c_str(), "rb");
  if (f == nullptr) {
    throw Error(ErrorCategory::io, path.string(),
                std::string("cannot open for reading (") + std::strerror(errno) + ")");
  }
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{f};
  auto read_exact = [&](void* dst, std::size_t n) {
    if (std::fread(dst, 1, n, f) != n) bad_npy(path, "file is truncated");
  };

  unsigned char pre[8];
  read_exact(pre, sizeof pre);
  if (std::memcmp(pre, kMagic, kMagicSize) != 0) bad_npy(path, "missing \\x93NUMPY magic");
  const int major = pre[6];
  std::size_t header_len = 0;
  std::size_t preamble = 0;
  if (major == 1) {
    unsigned char len[2];
    read_exact(len, 2);
    header_len = len[0] | (static_cast<std::size_t>(len[1]) << 8);
    preamble = 10;
  } else if (major == 2 || major == 3) {
    unsigned char len[4];
    read_exact(len, 4);
    header_len = len[0] | (static_cast<std::size_t>(len[1]) << 8) |
                 (static_cast<std::size_t>(len[2]) << 16) |
                 (static_cast<std::size_t>(len[3]) << 24);
    preamble = 12;
  } else {
    bad_npy(path, "unsupported NPY version " + std::to_string(major));
  }
  if (header_len > file_size) bad_npy(path, "file is truncated");
  std::string header(header_len, '\0');
  read_exact(header.data(), header_len);

  const auto dict = HeaderParser(header, path).parse();
  auto field = [&](const char* key) -> const HeaderValue& {
    const auto it = dict.find(key);
    if (it == dict.end()) bad_npy(path, std::string("header lacks '") + key + "'");
    return it->second;
  };
  const HeaderValue& descr = field("descr");
  if (descr.is_tuple || descr.text != "<f4") {
    bad_npy(path, "dtype is '" + descr.text + "', expected '<f4'");
  }
  if (field("fortran_order").text != "False") bad_npy(path, "Fortran order is not supported");
  const HeaderValue& shape = field("shape");
  if (!shape.is_tuple || shape.items.size() != 3) {
    bad_npy(path,
            "shape must be (H, W, 4), got " + std::to_string(shape.items.size()) + " dimensions");
  }
  const std::uint64_t h = parse_extent(shape.items[0], path);
  const std::uint64_t w = parse_extent(shape.items[1], path);
  const std::uint64_t c = parse_extent(shape.items[2], path);
  const auto max_extent = static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  if (c != 4) bad_npy(path, "last dimension is " + std::to_string(c) + ", expected 4 (RGBA)");
  if (h < 1 || w < 1 || h > max_extent || w > max_extent) {
    bad_npy(path, "height and width must be in [1, " + std::to_string(max_extent) + "]");
  }
  // h, w < 2^31, so h*w fits, but h*w*16 can wrap (h = w = 2^30 gives 0 bytes).
  if (h * w > std::numeric_limits<std::uint64_t>::max() / (4 * sizeof(float))) {
    bad_npy(path, "shape (" + std::to_string(h) + ", " + std::to_string(w) +
                      ", 4) has more bytes than 64 bits can count");
  }
  const std::uint64_t data_bytes = h * w * 4 * sizeof(float);
  if (file_size - preamble - header_len != data_bytes) {
    bad_npy(path, "file has " + std::to_string(file_size - preamble - header_len) +
                      " data bytes; shape (" + std::to_string(h) + ", " + std::to_string(w) +
                      ", 4) needs " + std::to_string(data_bytes));
  }

  check_host_allocation(data_bytes, path.string());
  Image image(static_cast<int>(w), static_cast<int>(h));
  read_exact(image.rgba.data(), data_bytes);
  if constexpr (std::endian::native != std::endian::little) {
    io_detail::swap_bytes(image.rgba.data(), image.rgba.size(), sizeof(float));
  }
  return image;
}

}  // namespace volren
