#include "cosim/runner/sumo_config.hpp"

#include <cmath>
#include <cstdlib>
#include <pugixml.hpp>

#include "cosim/runner/scenario.hpp"
#include "cosim/runner/sumo_args.hpp"
#include "params/input_file.hpp"

namespace eco::cosim {

namespace fs = std::filesystem;

std::vector<std::string> SumoConfigFile::files(const std::string& option) const {
  std::vector<std::string> out;
  const auto it = options.find(option);
  if (it == options.end()) return out;
  for (const auto& f : splitFileList(it->second)) {
    out.push_back(fs::path(f).is_absolute() ? f : (path.parent_path() / f).lexically_normal().string());
  }
  return out;
}

double SumoConfigFile::number(const std::string& option, double fallback) const {
  const auto it = options.find(option);
  if (it == options.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v)) {
    throw ScenarioError(path.string() + ": <" + option + " value=\"" + it->second + "\">: expected a number");
  }
  return v;
}

SumoConfigFile readSumoConfig(const std::string& path) {
  SumoConfigFile cfg;
  cfg.path = fs::absolute(path);
  try {
    params::requireInputFile(cfg.path.string(), "a SUMO configuration (.sumocfg)");
  } catch (const std::runtime_error& e) {
    throw ScenarioError(e.what());
  }
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_file(cfg.path.c_str());
  if (!r) {
    throw ScenarioError(cfg.path.string() + ": not a readable SUMO configuration (" + r.description() + " at byte " +
                        std::to_string(r.offset) + ")");
  }
  const pugi::xml_node root = doc.child("configuration");
  if (!root) throw ScenarioError(cfg.path.string() + ": expected a <configuration> root element");
  // Options sit in sections (<input>, <time>, ...) or directly below the root; SUMO accepts both.
  for (const pugi::xml_node& n : root.children()) {
    if (n.type() != pugi::node_element) continue;
    if (const pugi::xml_attribute v = n.attribute("value")) {
      cfg.options[n.name()] = v.value();
      continue;
    }
    for (const pugi::xml_node& o : n.children()) {
      if (const pugi::xml_attribute v = o.attribute("value")) cfg.options[o.name()] = v.value();
    }
  }
  return cfg;
}

}  // namespace eco::cosim
