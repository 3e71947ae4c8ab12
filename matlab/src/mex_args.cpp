// Argument reading, output arrays and errors shared by volren_mex's commands (mex_args.hpp).
#include "mex_args.hpp"

#include <cctype>
#include <cmath>
#include <cstring>

namespace volren::mex {

void invalid(const std::string& argument, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, argument, rule);
}

std::string camel_case(const std::string& code) {
  std::string out;
  bool upper = false;
  for (char c : code) {
    if (c == '_' || c == '-' || c == ' ') {
      upper = !out.empty();
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out.empty() ? std::string("unknown") : out;
}

std::string error_identifier(ErrorCategory category) {
  return "volren:" + camel_case(volren::to_string(category));
}

// ---------------------------------------------------------------------------------------------
// Reading arguments.

std::string class_of(const mxArray* a) { return a == nullptr ? "nothing" : mxGetClassName(a); }

bool is_real_array(const mxArray* a) {
  return a != nullptr && (mxIsNumeric(a) || mxIsLogical(a)) && !mxIsComplex(a) && !mxIsSparse(a);
}

namespace {

template <class T>
void append_as_double(const mxArray* a, std::vector<double>& out) {
  const T* p = static_cast<const T*>(mxGetData(a));
  const std::size_t n = mxGetNumberOfElements(a);
  out.reserve(out.size() + n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<double>(p[i]));
}

}  // namespace

std::vector<double> doubles(const mxArray* a, const std::string& name) {
  if (!is_real_array(a)) {
    invalid(name, "must be a real, non-sparse numeric array, got " + class_of(a) +
                      (a != nullptr && mxIsComplex(a) ? " (complex)" : ""));
  }
  std::vector<double> out;
  if (mxGetNumberOfElements(a) == 0) return out;
  switch (mxGetClassID(a)) {
    case mxDOUBLE_CLASS:
      append_as_double<double>(a, out);
      break;
    case mxSINGLE_CLASS:
      append_as_double<float>(a, out);
      break;
    case mxINT8_CLASS:
      append_as_double<std::int8_t>(a, out);
      break;
    case mxUINT8_CLASS:
      append_as_double<std::uint8_t>(a, out);
      break;
    case mxINT16_CLASS:
      append_as_double<std::int16_t>(a, out);
      break;
    case mxUINT16_CLASS:
      append_as_double<std::uint16_t>(a, out);
      break;
    case mxINT32_CLASS:
      append_as_double<std::int32_t>(a, out);
      break;
    case mxUINT32_CLASS:
      append_as_double<std::uint32_t>(a, out);
      break;
    case mxINT64_CLASS:
      append_as_double<std::int64_t>(a, out);
      break;
    case mxUINT64_CLASS:
      append_as_double<std::uint64_t>(a, out);
      break;
    case mxLOGICAL_CLASS:
      append_as_double<mxLogical>(a, out);
      break;
    default:
      invalid(name, "has unsupported class " + class_of(a));
  }
  return out;
}

std::vector<double> finite_values(const mxArray* a, const std::string& name, std::size_t count) {
  std::vector<double> v = doubles(a, name);
  if (v.size() != count) {
    invalid(name,
            "must have " + std::to_string(count) + " elements, got " + std::to_string(v.size()));
  }
  for (double x : v) {
    if (!std::isfinite(x)) invalid(name, "must be finite, got " + std::to_string(x));
  }
  return v;
}

double scalar(const mxArray* a, const std::string& name) {
  return finite_values(a, name, 1).front();
}

int positive_int(const mxArray* a, const std::string& name) {
  const double v = scalar(a, name);
  if (v < 1 || v > 2147483647.0 || v != std::floor(v)) {
    invalid(name, "must be a positive integer, got " + std::to_string(v));
  }
  return static_cast<int>(v);
}

std::string text(const mxArray* a, const std::string& name) {
  if (a == nullptr || !mxIsChar(a) || (mxGetM(a) > 1 && mxGetNumberOfElements(a) > 0)) {
    invalid(name, "must be a character row vector, got " + class_of(a));
  }
  char* s = mxArrayToString(a);
  if (s == nullptr) invalid(name, "could not be read as text");
  std::string out(s);
  mxFree(s);
  return out;
}

std::uint64_t uint64_scalar(const mxArray* a, const std::string& name) {
  if (a == nullptr || mxGetClassID(a) != mxUINT64_CLASS || mxGetNumberOfElements(a) != 1 ||
      mxIsComplex(a)) {
    invalid(name, "must be a uint64 scalar (a handle made by volren_mex), got " + class_of(a));
  }
  return *static_cast<const std::uint64_t*>(mxGetData(a));
}

const mxArray* field(const mxArray* s, const char* name, const std::string& at) {
  if (s == nullptr || !mxIsStruct(s) || mxGetNumberOfElements(s) != 1) {
    invalid(at, "must be a scalar struct, got " + class_of(s));
  }
  const mxArray* f = mxGetField(s, 0, name);
  if (f == nullptr) invalid(at + "." + name, "is missing");
  return f;
}

Vec3 vec3(const std::vector<double>& v, std::size_t offset) {
  return {static_cast<float>(v[offset]), static_cast<float>(v[offset + 1]),
          static_cast<float>(v[offset + 2])};
}

Dims dims_of(const mxArray* a, const std::string& name, double max) {
  const std::vector<double> d = finite_values(a, name, 3);
  for (const double e : d) {
    if (e < 1 || e != std::floor(e) || e > max) {
      invalid(name, "must be positive integers, got " + std::to_string(e));
    }
  }
  return {static_cast<std::size_t>(d[0]), static_cast<std::size_t>(d[1]),
          static_cast<std::size_t>(d[2])};
}

Dims volume_dims(const mxArray* a, const std::string& name) {
  const mwSize nd = mxGetNumberOfDimensions(a);
  const mwSize* d = mxGetDimensions(a);
  for (mwSize i = 3; i < nd; ++i) {
    if (d[i] != 1) invalid(name, "must have at most 3 dimensions, got " + std::to_string(nd));
  }
  Dims dims{static_cast<std::size_t>(d[0]), nd > 1 ? static_cast<std::size_t>(d[1]) : 1,
            nd > 2 ? static_cast<std::size_t>(d[2]) : 1};
  if (dims.x == 0 || dims.y == 0 || dims.z == 0) invalid(name, "must not be empty");
  return dims;
}

Volume borrow_array(const mxArray* a, const std::string& name) {
  if (!is_real_array(a)) {
    invalid(name, "must be a real, non-sparse numeric array, got " + class_of(a));
  }
  const Dims dims = volume_dims(a, name);
  const std::size_t n = mxGetNumberOfElements(a);
  switch (mxGetClassID(a)) {
    case mxSINGLE_CLASS:
      return Volume::borrow(dims, static_cast<const float*>(mxGetData(a)), n);
    case mxUINT16_CLASS:
      return Volume::borrow(dims, static_cast<const std::uint16_t*>(mxGetData(a)), n);
    case mxUINT8_CLASS:
      return Volume::borrow(dims, static_cast<const std::uint8_t*>(mxGetData(a)), n);
    default:
      invalid(name,
              "must be single, uint8 or uint16 (Volume converts other types), got " + class_of(a));
  }
}

// ---------------------------------------------------------------------------------------------
// Writing outputs.

mxArray* numeric_array(std::span<const mwSize> dims, mxClassID cls) {
  mxArray* a = mxCreateNumericArray(dims.size(), dims.data(), cls, mxREAL);
  if (a == nullptr) throw Error(ErrorCategory::out_of_host_memory, "output", "allocation failed");
  return a;
}

mxArray* double_scalar(double v) { return mxCreateDoubleScalar(v); }

mxArray* uint64_value(std::uint64_t v) {
  const mwSize dims[2] = {1, 1};
  mxArray* a = numeric_array(dims, mxUINT64_CLASS);
  *static_cast<std::uint64_t*>(mxGetData(a)) = v;
  return a;
}

mxArray* string_array(const std::string& s) { return mxCreateString(s.c_str()); }

mxArray* cell_of_strings(const std::vector<std::string>& items, bool column) {
  mxArray* c = column ? mxCreateCellMatrix(items.size(), 1) : mxCreateCellMatrix(1, items.size());
  for (std::size_t i = 0; i < items.size(); ++i) mxSetCell(c, i, string_array(items[i]));
  return c;
}

namespace {

mxClassID class_for(SampleType type) {
  switch (type) {
    case SampleType::uint8:
      return mxUINT8_CLASS;
    case SampleType::uint16:
      return mxUINT16_CLASS;
    case SampleType::float32:
      break;
  }
  return mxSINGLE_CLASS;
}

}  // namespace

mxArray* array_from_volume(const Volume& v) {
  // x fastest is MATLAB's column-major order, so it is one memcpy.
  const Dims d = v.dims();
  const mwSize dims[3] = {mw(d.x), mw(d.y), mw(d.z)};
  mxArray* a = numeric_array(dims, class_for(v.type()));
  std::memcpy(mxGetData(a), v.data(), v.bytes());
  return a;
}

// ---------------------------------------------------------------------------------------------
// Call.

const mxArray* Call::at(int i, const char* what) const {
  if (i >= nrhs) {
    invalid(what, "missing: volren_mex('" + command + "') needs argument " + std::to_string(i + 2) +
                      " (" + what + ")");
  }
  return prhs[i];
}

void Call::outputs(int max) const {
  if (nlhs > max) {
    invalid("outputs", "volren_mex('" + command + "') returns at most " + std::to_string(max) +
                           " outputs, " + std::to_string(nlhs) + " requested");
  }
}

void Call::inputs(int max) const {
  if (nrhs > max) {
    invalid("arguments", "volren_mex('" + command + "') takes at most " + std::to_string(max) +
                             " arguments after the command, got " + std::to_string(nrhs));
  }
}

}  // namespace volren::mex
