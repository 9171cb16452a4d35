#include "params/option_check.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace eco::params {
namespace {

[[noreturn]] void fail(const char* option, const std::string& value, const std::string& expected) {
  throw std::invalid_argument(std::string(option) + " " + value + ": expected " + expected);
}

std::string unitSuffix(const char* unit) { return (unit && *unit) ? std::string(" ") + unit : std::string(); }

}  // namespace

std::string showNumber(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.7g", v);
  return b;
}

void requireRange(const char* option, double v, double lo, double hi, const char* unit) {
  if (!(std::isfinite(v) && v >= lo && v <= hi)) {
    fail(option, showNumber(v), "a finite value in [" + showNumber(lo) + ", " + showNumber(hi) + "]" + unitSuffix(unit));
  }
}

void requireAboveUpTo(const char* option, double v, double lo, double hi, const char* unit) {
  if (!(std::isfinite(v) && v > lo && v <= hi)) {
    fail(option, showNumber(v), "a finite value in (" + showNumber(lo) + ", " + showNumber(hi) + "]" + unitSuffix(unit));
  }
}

void requireIntRange(const char* option, long long v, long long lo, long long hi, const char* unit) {
  if (v < lo || v > hi) {
    fail(option, std::to_string(v), "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]" +
                                        unitSuffix(unit));
  }
}

double parseNumber(const char* option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0') fail(option, "'" + text + "'", "a number");
  return v;
}

}  // namespace eco::params
