#pragma once
// Checks of option values: every number an option carries must be finite and inside the range its --help
// documents, or the command stops with one error naming the option, the value and the range. Used by the
// command line and by the components that declare their own options (mpc/config.hpp).
// Boost.Program_options reads "nan" and "inf" as doubles, so a plain `v < lo || v > hi` lets NaN through.
#include <string>

namespace eco::params {

// Throws std::invalid_argument "OPTION VALUE: expected a finite value in [LO, HI] UNIT" unless lo <= v <= hi.
void requireRange(const char* option, double v, double lo, double hi, const char* unit);
// As requireRange with the open lower bound (lo, hi].
void requireAboveUpTo(const char* option, double v, double lo, double hi, const char* unit);
// Integers: lo <= v <= hi.
void requireIntRange(const char* option, long long v, long long lo, long long hi, const char* unit);

// The whole of `text` as a number (no trailing characters); std::invalid_argument naming the option otherwise.
double parseNumber(const char* option, const std::string& text);

// A value printed as the user would have typed it (%.7g; nan and inf as such).
std::string showNumber(double v);

}  // namespace eco::params
