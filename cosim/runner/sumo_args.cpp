#include "cosim/runner/sumo_args.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>

namespace eco::cosim {
namespace {

// SUMO's one-letter abbreviations of the options a scenario is likely to repeat.
const std::map<std::string, std::string>& shortNames() {
  static const std::map<std::string, std::string> m = {
      {"c", "configuration-file"}, {"n", "net-file"}, {"r", "route-files"},
      {"a", "additional-files"},   {"b", "begin"},    {"e", "end"}};
  return m;
}

bool isOption(const std::string& t) {
  if (t.size() < 2 || t[0] != '-') return false;
  const unsigned char c = static_cast<unsigned char>(t[1]);
  return !(std::isdigit(c) || c == '.');  // "-5", "-.5": a negative number, the previous option's value
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\n") - b + 1);
}

}  // namespace

std::vector<SumoOption> parseSumoArgs(const std::vector<std::string>& tokens) {
  std::vector<SumoOption> out;
  for (const auto& t : tokens) {
    if (!isOption(t)) {
      if (out.empty()) {
        throw std::invalid_argument("--sumo-arg " + t + ": a value before any SUMO option (expected --NAME first)");
      }
      out.back().values.push_back(t);
      continue;
    }
    const bool long_form = t.rfind("--", 0) == 0;
    std::string name = t.substr(long_form ? 2 : 1);
    std::string value;
    const auto eq = name.find('=');
    const bool has_value = eq != std::string::npos;
    if (has_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (!long_form) {
      const auto it = shortNames().find(name);
      if (it != shortNames().end()) name = it->second;
    }
    if (name.empty()) throw std::invalid_argument("--sumo-arg " + t + ": expected --NAME or --NAME=VALUE");
    out.push_back(SumoOption{name, {}});
    if (has_value) out.back().values.push_back(value);
  }
  return out;
}

std::vector<std::string> sumoTokens(const std::vector<SumoOption>& options) {
  std::vector<std::string> out;
  for (const auto& o : options) {
    out.push_back("--" + o.name);
    out.insert(out.end(), o.values.begin(), o.values.end());
  }
  return out;
}

std::vector<std::string> mergeSumoArgs(const std::vector<std::string>& earlier, const std::vector<std::string>& later) {
  std::vector<SumoOption> merged = parseSumoArgs(earlier);
  for (auto& o : parseSumoArgs(later)) {
    const auto it = std::find_if(merged.begin(), merged.end(), [&](const SumoOption& m) { return m.name == o.name; });
    if (it != merged.end()) {
      *it = std::move(o);
    } else {
      merged.push_back(std::move(o));
    }
  }
  // A name repeated within one list (the user's --sumo-arg twice): its last occurrence wins.
  std::vector<SumoOption> unique;
  for (auto it = merged.rbegin(); it != merged.rend(); ++it) {
    const bool seen =
        std::any_of(unique.begin(), unique.end(), [&](const SumoOption& u) { return u.name == it->name; });
    if (!seen) unique.insert(unique.begin(), *it);
  }
  return sumoTokens(unique);
}

std::vector<std::string> takeFileList(std::vector<SumoOption>* options, const std::string& name) {
  std::vector<std::string> files;
  for (auto it = options->begin(); it != options->end();) {
    if (it->name != name) {
      ++it;
      continue;
    }
    for (const auto& v : it->values) {
      for (auto& f : splitFileList(v)) files.push_back(std::move(f));
    }
    it = options->erase(it);
  }
  return files;
}

std::string lastValue(const std::vector<SumoOption>& options, const std::string& name) {
  std::string v;
  for (const auto& o : options) {
    if (o.name == name && !o.values.empty()) v = o.values.back();
  }
  return v;
}

std::vector<std::string> splitFileList(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const std::string f = trim(list.substr(start, comma - start));
    if (!f.empty()) out.push_back(f);
    start = comma + 1;
  }
  return out;
}

std::string joinFileList(const std::vector<std::string>& files) {
  std::string out;
  for (const auto& f : files) {
    if (f.find(',') != std::string::npos) {
      throw std::invalid_argument("file '" + f + "': SUMO reads ',' as its file-list separator, so this path cannot "
                                  "be given to it (choose an --out directory and files without ',')");
    }
    out += (out.empty() ? "" : ",") + f;
  }
  return out;
}

}  // namespace eco::cosim
