// Boost.Program_options' error text for values that hold its own placeholders ("%value%"): Boost replaces a
// placeholder until none is left, so without params::errorText the text grows until memory runs out.
#include <gtest/gtest.h>

#include <boost/program_options.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "params/option_error.hpp"

namespace po = boost::program_options;

namespace {

// The error of parsing and storing argv (or a config file's text when config is given).
std::string errorOfParse(const std::vector<std::string>& argv, const char* config = nullptr) {
  double gamma = 0.0;
  po::options_description desc;
  desc.add_options()("gamma", po::value(&gamma), "discount");
  po::variables_map vm;
  try {
    if (config) {
      std::istringstream in(config);
      po::store(po::parse_config_file(in, desc), vm);
    } else {
      po::store(po::command_line_parser(argv).options(desc).run(), vm);
    }
    po::notify(vm);
  } catch (const std::exception& e) {
    return eco::params::errorText(e);
  }
  ADD_FAILURE() << "parsed without error";
  return "";
}

}  // namespace

TEST(OptionError, PlaceholderInAValueIsQuotedNotExpandedWithoutEnd) {
  const std::string msg = errorOfParse({"--gamma", "%value%"});
  EXPECT_NE(msg.find("'%25value%25'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--gamma"), std::string::npos) << msg;
}

TEST(OptionError, PlaceholderInAConfigLineOrKeyIsQuoted) {
  EXPECT_NE(errorOfParse({}, "%invalid_line%\n").find("%25invalid_line%25"), std::string::npos);
  EXPECT_NE(errorOfParse({}, "gamma = %canonical_option%\n").find("%25canonical_option%25"), std::string::npos);
}

TEST(OptionError, OtherErrorsKeepTheirText) {
  EXPECT_EQ(errorOfParse({"--gamma", "0.5x"}), "the argument ('0.5x') for option '--gamma' is invalid");
  EXPECT_EQ(eco::params::errorText(std::runtime_error("plain")), "plain");
}
