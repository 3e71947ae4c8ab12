// Argument reading, output arrays and errors shared by volren_mex's commands.
//
// Every reader names the argument in the volren::Error it throws; mexFunction (mex_main.cpp)
// turns the error into a MATLAB error whose identifier is the error's category.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mex.h"
#include "volren/error.hpp"
#include "volren/math.hpp"
#include "volren/volume.hpp"

namespace volren::mex {

[[noreturn]] void invalid(const std::string& argument, const std::string& rule);

/// "invalid_argument" -> "invalidArgument": the identifier form MATLAB uses.
std::string camel_case(const std::string& code);
/// "volren:" + the category in camel case.
std::string error_identifier(ErrorCategory category);

// ---------------------------------------------------------------------------------------------
// Reading arguments.

std::string class_of(const mxArray* a);
bool is_real_array(const mxArray* a);
/// All elements of a real numeric or logical array, as doubles, in MATLAB's (column-major) order.
std::vector<double> doubles(const mxArray* a, const std::string& name);
/// Exactly `count` finite values.
std::vector<double> finite_values(const mxArray* a, const std::string& name, std::size_t count);
double scalar(const mxArray* a, const std::string& name);
int positive_int(const mxArray* a, const std::string& name);
std::string text(const mxArray* a, const std::string& name);
std::uint64_t uint64_scalar(const mxArray* a, const std::string& name);
/// Field `name` of the scalar struct `s` (called `at` in errors).
const mxArray* field(const mxArray* s, const char* name, const std::string& at);
Vec3 vec3(const std::vector<double>& v, std::size_t offset = 0);
/// Three positive integers [nx ny nz], each at most `max`.
Dims dims_of(const mxArray* a, const std::string& name, double max);

/// Dims of a volume array: at most three non-singleton dimensions, each >= 1.
Dims volume_dims(const mxArray* a, const std::string& name);
/// A borrowed view of a single, uint16 or uint8 array (MATLAB's column-major order is volren's
/// x-fastest layout, so nothing is copied).
Volume borrow_array(const mxArray* a, const std::string& name);

// ---------------------------------------------------------------------------------------------
// Writing outputs.

/// mwSize is signed in Octave and unsigned in MATLAB.
constexpr mwSize mw(std::size_t n) { return static_cast<mwSize>(n); }

mxArray* numeric_array(std::span<const mwSize> dims, mxClassID cls);
mxArray* double_scalar(double v);
mxArray* uint64_value(std::uint64_t v);
mxArray* string_array(const std::string& s);
mxArray* cell_of_strings(const std::vector<std::string>& items, bool column);
/// An [nx ny nz] array of the volume's own class holding a copy of its samples.
mxArray* array_from_volume(const Volume& v);

// ---------------------------------------------------------------------------------------------
// One call of volren_mex: the command and its arguments after the command.

struct Call {
  std::string command;
  int nlhs;
  mxArray** plhs;
  int nrhs;  ///< arguments after the command
  const mxArray** prhs;

  /// Argument i (0 = the first after the command), named `what` in the error when missing.
  const mxArray* at(int i, const char* what) const;
  /// Refuses more than `max` outputs.
  void outputs(int max) const;
  /// Refuses more than `max` arguments after the command.
  void inputs(int max) const;
};

}  // namespace volren::mex
