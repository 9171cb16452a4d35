#include "params/option_error.hpp"

#include <boost/program_options/errors.hpp>

namespace eco::params {
namespace {

namespace po = boost::program_options;

std::string escapePercent(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '%' ? std::string("%25") : std::string(1, c);
  return out;
}

// A copy of the error whose substitutions (protected members) are escaped; the defaults are Boost's own text.
struct EscapedError : po::error_with_option_name {
  explicit EscapedError(const po::error_with_option_name& e) : po::error_with_option_name(e) {
    for (auto& entry : m_substitutions) entry.second = escapePercent(entry.second);
  }
};

}  // namespace

std::string errorText(const std::exception& e) {
  if (const auto* named = dynamic_cast<const po::error_with_option_name*>(&e)) return EscapedError(*named).what();
  return e.what();
}

}  // namespace eco::params
