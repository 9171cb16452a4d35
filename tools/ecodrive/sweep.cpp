#include "sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "sweep_manifest.hpp"

namespace eco::sweep {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

int parseSeed(const std::string& item, const std::string& whole) {
  std::size_t used = 0;
  long v = -1;
  try {
    v = std::stol(item, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != item.size() || item.empty() || v < 0 || v > 2147483647L) {
    throw std::invalid_argument("--seeds " + whole + ": '" + item + "': expected an integer >= 0 or a range A-B");
  }
  return static_cast<int>(v);
}

// nlohmann-json's SAX parser over the text, flattening one level of nested objects into "outer.inner" keys.
// SAX rather than a json value: the keys keep their order and a float keeps the text it was written with.
class FlatHandler : public nlohmann::json_sax<nlohmann::json> {
 public:
  FlatHandler(const std::string& source, std::vector<std::pair<std::string, JsonValue>>* out)
      : source_(source), out_(out) {}

  bool null() override { return add({}); }
  bool boolean(bool b) override {
    JsonValue v;
    v.kind = JsonValue::Kind::kBool;
    v.flag = b;
    v.text = b ? "true" : "false";
    return add(v);
  }
  bool number_integer(number_integer_t n) override { return addNumber(std::to_string(n), static_cast<double>(n)); }
  bool number_unsigned(number_unsigned_t n) override {
    return addNumber(std::to_string(n), static_cast<double>(n));
  }
  bool number_float(number_float_t x, const string_t& text) override { return addNumber(text, x); }
  bool string(string_t& s) override {
    JsonValue v;
    v.kind = JsonValue::Kind::kString;
    v.text = s;
    return add(v);
  }
  bool binary(binary_t&) override { fail("a string, number, true, false or null"); }
  bool start_object(std::size_t) override {
    // The document itself is depth 1, an object inside it depth 2; a run writes nothing deeper.
    if (++depth_ > 2) fail("key \"" + key_ + "\": a string, number, true, false or null (objects nest one level only)");
    if (depth_ == 2) prefix_ = key_ + ".";
    return true;
  }
  bool end_object() override {
    if (--depth_ == 1) prefix_.clear();
    return true;
  }
  bool key(string_t& k) override {
    key_ = prefix_ + k;
    for (const auto& e : *out_) {
      if (e.first == key_) fail("a key not seen before (\"" + key_ + "\" repeats)");
    }
    return true;
  }
  bool start_array(std::size_t) override {
    if (depth_ == 0) fail("an object, not an array");
    fail("key \"" + key_ + "\": a string, number, true, false or null (no arrays in a run's summary)");
  }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) override {
    // nlohmann's text after its "[json.exception.parse_error.N] " tag.
    std::string what = e.what();
    if (const auto tag = what.find("] "); tag != std::string::npos) what = what.substr(tag + 2);
    throw std::runtime_error(source_ + ": offset " + std::to_string(position) + ": " + what);
  }

 private:
  [[noreturn]] void fail(const std::string& expected) const {
    throw std::runtime_error(source_ + ": expected " + expected);
  }
  bool add(JsonValue v) {
    if (depth_ == 0) fail("an object");
    out_->emplace_back(key_, std::move(v));
    return true;
  }
  bool addNumber(const std::string& text, double x) {
    JsonValue v;
    v.kind = JsonValue::Kind::kNumber;
    v.text = text;
    v.number = x;
    return add(v);
  }

  const std::string& source_;
  std::vector<std::pair<std::string, JsonValue>>* out_;
  int depth_ = 0;
  std::string prefix_, key_;
};

std::string fmt(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// One number for table.csv: %.6g keeps the table readable and is far below the runs' own noise.
std::string csvNumber(double v) { return std::isnan(v) ? std::string() : fmt("%.6g", v); }

std::string spreadCell(const Spread& s, const char* f) {
  if (s.n == 0) return "-";
  std::string out = fmt(f, s.mean);
  out += " ± " + (std::isnan(s.std) ? std::string("-") : fmt(f, s.std));
  out += " (" + fmt(f, s.min) + " – " + fmt(f, s.max) + ")";
  return out;
}

}  // namespace

std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<std::string> splitList(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    item = trim(item);
    if (item.empty()) throw std::invalid_argument(option + " " + text + ": an empty item (expected A,B,C)");
    if (std::find(out.begin(), out.end(), item) != out.end()) {
      throw std::invalid_argument(option + " " + text + ": '" + item + "' given twice");
    }
    out.push_back(item);
  }
  if (!text.empty() && text.back() == ',') throw std::invalid_argument(option + " " + text + ": trailing ','");
  if (out.empty()) throw std::invalid_argument(option + ": empty list (expected A,B,C)");
  return out;
}

std::vector<int> parseSeeds(const std::string& text) {
  std::vector<int> out;
  for (const std::string& item : splitList(text, "--seeds")) {
    const auto dash = item.find('-', 1);  // from 1: a leading '-' is a sign, and refused by parseSeed
    if (dash == std::string::npos) {
      out.push_back(parseSeed(item, text));
      continue;
    }
    const int a = parseSeed(trim(item.substr(0, dash)), text);
    const int b = parseSeed(trim(item.substr(dash + 1)), text);
    if (b < a) throw std::invalid_argument("--seeds " + text + ": range '" + item + "': expected A <= B");
    for (int s = a; s <= b; ++s) out.push_back(s);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (std::find(out.begin(), out.begin() + i, out[i]) != out.begin() + i) {
      throw std::invalid_argument("--seeds " + text + ": seed " + std::to_string(out[i]) + " given twice");
    }
  }
  return out;
}

std::string corridorLabel(const std::string& corridor) {
  const fs::path p(corridor);
  if (p.extension() == ".sumocfg") return p.stem().string();
  return corridor;
}

std::vector<RunKey> crossProduct(const std::vector<std::string>& corridors, const std::vector<std::string>& densities,
                                 const std::vector<int>& seeds, const std::vector<std::string>& controllers) {
  std::map<std::string, std::string> by_label;
  for (const auto& c : corridors) {
    const std::string label = corridorLabel(c);
    if (label.empty() || label.find('/') != std::string::npos || label == "." || label == "..") {
      throw std::invalid_argument("--corridor " + c + ": expected a corridor name or a PATH.sumocfg");
    }
    const auto [it, fresh] = by_label.emplace(label, c);
    if (!fresh) {
      throw std::invalid_argument("--corridor: " + it->second + " and " + c + " would share the folder '" + label +
                                  "' (rename one .sumocfg)");
    }
  }
  std::vector<RunKey> out;
  out.reserve(corridors.size() * densities.size() * seeds.size() * controllers.size());
  for (const auto& c : corridors) {
    for (const auto& d : densities) {
      for (int s : seeds) {
        for (const auto& x : controllers) out.push_back({c, corridorLabel(c), d, s, x});
      }
    }
  }
  return out;
}

fs::path runFolder(const fs::path& out_dir, const RunKey& k) {
  return out_dir / k.label / k.density / ("seed" + std::to_string(k.seed));
}
fs::path controllerFolder(const fs::path& out_dir, const RunKey& k) { return runFolder(out_dir, k) / k.controller; }
fs::path summaryPath(const fs::path& out_dir, const RunKey& k) { return controllerFolder(out_dir, k) / "summary.json"; }
fs::path logPath(const fs::path& out_dir, const RunKey& k) { return controllerFolder(out_dir, k) / "run.log"; }

std::string describe(const RunKey& k) {
  return k.label + "/" + k.density + "/seed" + std::to_string(k.seed) + "/" + k.controller;
}

std::vector<std::string> childArgv(const fs::path& out_dir, const RunKey& k,
                                   const std::vector<std::string>& extra_args) {
  std::vector<std::string> argv = {"ecodrive",     "run",
                                   "--corridor",   k.corridor,
                                   "--controller", k.controller,
                                   "--density",    k.density,
                                   "--seed",       std::to_string(k.seed),
                                   "--out",        runFolder(out_dir, k).string()};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  return argv;
}

FlatJson FlatJson::parse(const std::string& text, const std::string& source) {
  FlatJson j;
  j.source_ = source;
  FlatHandler handler(source, &j.entries_);
  nlohmann::json::sax_parse(text, &handler);
  return j;
}

FlatJson FlatJson::readFile(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path.string() + ": cannot read");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse(ss.str(), path.string());
}

const JsonValue* FlatJson::find(const std::string& key) const {
  for (const auto& e : entries_) {
    if (e.first == key) return &e.second;
  }
  return nullptr;
}

const JsonValue& FlatJson::get(const std::string& key, JsonValue::Kind kind, const char* expected) const {
  const JsonValue* v = find(key);
  if (!v) throw std::runtime_error(source_ + ": key \"" + key + "\" is missing (expected " + expected + ")");
  if (v->kind != kind) throw std::runtime_error(source_ + ": key \"" + key + "\": expected " + expected);
  return *v;
}

double FlatJson::number(const std::string& key) const { return get(key, JsonValue::Kind::kNumber, "a number").number; }
bool FlatJson::flag(const std::string& key) const { return get(key, JsonValue::Kind::kBool, "true or false").flag; }
std::string FlatJson::string(const std::string& key) const {
  return get(key, JsonValue::Kind::kString, "a string").text;
}

RunState runState(const fs::path& out_dir, const RunKey& k) {
  const fs::path p = summaryPath(out_dir, k);
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return RunState::kMissing;
  try {
    const FlatJson j = FlatJson::readFile(p);
    return j.flag("complete") && j.string("controller") == k.controller ? RunState::kComplete : RunState::kIncomplete;
  } catch (const std::runtime_error&) {
    return RunState::kIncomplete;
  }
}

std::optional<std::string> summaryError(const fs::path& out_dir, const RunKey& k) {
  const fs::path summary = summaryPath(out_dir, k);
  std::error_code ec;
  if (!fs::is_regular_file(summary, ec)) return std::nullopt;
  try {
    const FlatJson j = FlatJson::readFile(summary);
    const JsonValue* e = j.find("error");
    return (e && e->kind == JsonValue::Kind::kString) ? e->text : std::string();
  } catch (const std::runtime_error& e) {
    return std::string(e.what());
  }
}

std::string failureDetail(const fs::path& out_dir, const RunKey& k) {
  const std::optional<std::string> error = summaryError(out_dir, k);
  std::string detail = !error ? "no summary.json" : error->empty() ? "summary.json says complete: false" : *error;
  const std::string last = eco::cli::lastLine(logPath(out_dir, k).string());
  if (!last.empty() && last.rfind("# ", 0) != 0 && detail.find(last) == std::string::npos) detail += "; log: " + last;
  return detail;
}

bool RunResult::complete() const {
  if (!summary) return false;
  const JsonValue* c = summary->find("complete");
  return c && c->kind == JsonValue::Kind::kBool && c->flag;
}

std::vector<RunResult> collectResults(const fs::path& out_dir, const std::vector<RunKey>& keys) {
  std::vector<RunResult> out;
  out.reserve(keys.size());
  for (const auto& k : keys) {
    RunResult r{k, std::nullopt, ""};
    if (const auto m = readManifest(manifestPath(out_dir, k))) r.config_hash = m->value("config_hash", "");
    const fs::path p = summaryPath(out_dir, k);
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) {
      try {
        r.summary = FlatJson::readFile(p);
      } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "ecodrive sweep: warning: %s (counted as a failed run)\n", e.what());
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

const std::vector<std::string>& summaryKeys() {
  static const std::vector<std::string> keys = {
      "complete",       "fuel_g",        "fuel_corrected_g", "travel_time_s",
      "stops",          "soc_start",     "soc_end",          "red_light_violations",
      "collisions",     "teleports",     "overrides",        "infeasible_horizons", "incomplete_plans",
      "solver_ms_mean", "solver_ms_var", "solver_ms_max"};
  return keys;
}

void writeResultsCsv(std::ostream& os, const std::vector<RunResult>& results) {
  // The identity columns come from the sweep, not from the summary (a failed run may have none).
  const std::set<std::string> identity = {"corridor", "density", "seed", "controller"};
  std::vector<std::string> columns = summaryKeys();
  std::set<std::string> seen(columns.begin(), columns.end());
  for (const auto& r : results) {
    if (!r.summary) continue;
    for (const auto& [key, value] : r.summary->entries()) {
      if (identity.count(key) || seen.count(key)) continue;
      seen.insert(key);
      columns.push_back(key);
    }
  }
  os << "corridor,density,seed,controller,config_hash";
  for (const auto& c : columns) os << ',' << csvCell(c);
  os << '\n';
  for (const auto& r : results) {
    os << csvCell(r.key.label) << ',' << csvCell(r.key.density) << ',' << r.key.seed << ','
       << csvCell(r.key.controller) << ',' << csvCell(r.config_hash);
    for (const auto& c : columns) {
      os << ',';
      if (c == "complete") {
        os << (r.complete() ? "true" : "false");
        continue;
      }
      const JsonValue* v = r.summary ? r.summary->find(c) : nullptr;
      if (v) os << csvCell(v->text);
    }
    os << '\n';
  }
}

Spread spreadOf(const std::vector<double>& xs) {
  Spread s;
  s.n = static_cast<int>(xs.size());
  if (xs.empty()) return s;
  double sum = 0.0;
  for (double x : xs) sum += x;
  s.mean = sum / s.n;
  s.min = *std::min_element(xs.begin(), xs.end());
  s.max = *std::max_element(xs.begin(), xs.end());
  if (s.n >= 2) {
    double ss = 0.0;
    for (double x : xs) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / (s.n - 1));
  }
  return s;
}

std::vector<TableRow> summarize(const std::vector<RunResult>& results) {
  // Baseline's SoC-corrected fuel per (corridor, density, seed), for the pairs.
  std::map<std::tuple<std::string, std::string, int>, double> base_fuel;
  for (const auto& r : results) {
    if (r.key.controller != "baseline" || !r.complete()) continue;
    const double f = r.summary->number("fuel_corrected_g");
    if (!(f > 0.0)) {
      throw std::runtime_error(r.summary->source() + ": fuel_corrected_g = " + fmt("%g", f) +
                               ": expected > 0 (the saving vs baseline divides by it)");
    }
    base_fuel[{r.key.label, r.key.density, r.key.seed}] = f;
  }
  struct Acc {
    TableRow row;
    std::vector<double> saving, time, stops;
  };
  std::vector<Acc> acc;
  for (const auto& r : results) {
    auto it = std::find_if(acc.begin(), acc.end(), [&](const Acc& a) {
      return a.row.corridor == r.key.label && a.row.density == r.key.density && a.row.controller == r.key.controller;
    });
    if (it == acc.end()) {
      acc.push_back({});
      it = acc.end() - 1;
      it->row.corridor = r.key.label;
      it->row.density = r.key.density;
      it->row.controller = r.key.controller;
    }
    if (!r.complete()) {
      ++it->row.failed;
      continue;
    }
    ++it->row.runs;
    it->time.push_back(r.summary->number("travel_time_s"));
    it->stops.push_back(r.summary->number("stops"));
    const double fuel = r.summary->number("fuel_corrected_g");
    const auto b = base_fuel.find({r.key.label, r.key.density, r.key.seed});
    if (r.key.controller != "baseline" && b != base_fuel.end()) it->saving.push_back(100.0 * (1.0 - fuel / b->second));
  }
  std::vector<TableRow> rows;
  for (auto& a : acc) {
    a.row.saving_pct = spreadOf(a.saving);
    a.row.travel_time_s = spreadOf(a.time);
    a.row.stops = spreadOf(a.stops);
    rows.push_back(a.row);
  }
  return rows;
}

std::string tableMarkdown(const std::vector<TableRow>& rows) {
  std::ostringstream o;
  o << "| corridor | density | controller | runs | failed | paired | saving vs baseline % | travel time s | stops |\n"
    << "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const auto& r : rows) {
    o << "| " << r.corridor << " | " << r.density << " | " << r.controller << " | " << r.runs << " | " << r.failed
      << " | " << r.saving_pct.n << " | " << spreadCell(r.saving_pct, "%.1f") << " | "
      << spreadCell(r.travel_time_s, "%.1f") << " | " << spreadCell(r.stops, "%.1f") << " |\n";
  }
  return o.str();
}

std::string tableCsv(const std::vector<TableRow>& rows) {
  std::ostringstream o;
  o << "corridor,density,controller,runs,failed,paired";
  for (const char* m : {"saving_pct", "travel_time_s", "stops"}) {
    for (const char* s : {"mean", "std", "min", "max"}) o << ',' << m << '_' << s;
  }
  o << '\n';
  for (const auto& r : rows) {
    o << csvCell(r.corridor) << ',' << csvCell(r.density) << ',' << csvCell(r.controller) << ',' << r.runs << ','
      << r.failed << ',' << r.saving_pct.n;
    for (const Spread* s : {&r.saving_pct, &r.travel_time_s, &r.stops}) {
      o << ',' << csvNumber(s->mean) << ',' << csvNumber(s->std) << ',' << csvNumber(s->min) << ','
        << csvNumber(s->max);
    }
    o << '\n';
  }
  return o.str();
}

void writeFileAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + "." + std::to_string(getpid()) + ".partial";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(tmp.string() + ": cannot write");
    f << text;
    f.close();
    if (!f) throw std::runtime_error(tmp.string() + ": write failed");
  }
  fs::rename(tmp, path);
}

namespace {

// Index of v in order, or order.size() when absent (sorted after the known ones).
std::size_t rank(const std::vector<std::string>& order, const std::string& v) {
  return static_cast<std::size_t>(std::find(order.begin(), order.end(), v) - order.begin());
}

// seed<S> -> S; -1 when the name is not of that form.
int seedOfFolder(const std::string& name) {
  if (name.rfind("seed", 0) != 0 || name.size() == 4) return -1;
  const std::string digits = name.substr(4);
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) || digits.size() > 9) {
    return -1;
  }
  return std::stoi(digits);
}

std::vector<fs::path> subfolders(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory(ec) && e.path().filename().string().front() != '.') out.push_back(e.path());
  }
  return out;
}

}  // namespace

std::vector<RunKey> runsInFolder(const fs::path& out_dir, const std::vector<RunKey>& plan) {
  static const std::vector<std::string> kDensities = {"none", "light", "medium", "heavy"};
  static const std::vector<std::string> kControllers = {"baseline", "glosa", "eco-approach", "dp-mpc"};
  std::vector<RunKey> found;
  for (const auto& label : subfolders(out_dir)) {
    for (const auto& density : subfolders(label)) {
      for (const auto& seed : subfolders(density)) {
        const int s = seedOfFolder(seed.filename().string());
        if (s < 0) continue;
        for (const auto& x : subfolders(seed)) {
          std::error_code ec;
          const bool any = fs::exists(x / "summary.json", ec) || fs::exists(x / "run.json", ec) ||
                           fs::exists(x / "run.log", ec);
          if (!any) continue;
          const std::string l = label.filename().string();
          found.push_back({l, l, density.filename().string(), s, x.filename().string()});
        }
      }
    }
  }
  const auto same = [](const RunKey& a, const RunKey& b) {
    return a.label == b.label && a.density == b.density && a.seed == b.seed && a.controller == b.controller;
  };
  std::vector<RunKey> out;
  for (const auto& k : plan) {
    if (std::any_of(found.begin(), found.end(), [&](const RunKey& f) { return same(f, k); })) out.push_back(k);
  }
  std::vector<RunKey> others;
  for (const auto& f : found) {
    if (std::none_of(plan.begin(), plan.end(), [&](const RunKey& k) { return same(f, k); })) others.push_back(f);
  }
  std::sort(others.begin(), others.end(), [](const RunKey& a, const RunKey& b) {
    return std::make_tuple(a.label, rank(kDensities, a.density), a.density, a.seed, rank(kControllers, a.controller),
                           a.controller) < std::make_tuple(b.label, rank(kDensities, b.density), b.density, b.seed,
                                                           rank(kControllers, b.controller), b.controller);
  });
  out.insert(out.end(), others.begin(), others.end());
  return out;
}

void writePlan(const fs::path& out_dir, const SweepPlan& p) {
  const nlohmann::json j = {{"corridors", p.corridors},
                            {"densities", p.densities},
                            {"seeds", p.seeds},
                            {"controllers", p.controllers}};
  writeFileAtomically(out_dir / "sweep.json", j.dump(2) + "\n");
}

std::optional<SweepPlan> readPlan(const fs::path& out_dir) {
  const fs::path path = out_dir / "sweep.json";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  try {
    const nlohmann::json j = nlohmann::json::parse(ss.str());
    SweepPlan p;
    j.at("corridors").get_to(p.corridors);
    j.at("densities").get_to(p.densities);
    j.at("seeds").get_to(p.seeds);
    j.at("controllers").get_to(p.controllers);
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": expected the sweep's plan (corridors, densities, seeds, controllers): " +
                             e.what());
  }
}

std::string writeResultFiles(const fs::path& out_dir, const std::vector<RunResult>& results, const std::string& title) {
  std::ostringstream csv;
  writeResultsCsv(csv, results);
  writeFileAtomically(out_dir / "results.csv", csv.str());
  const std::vector<TableRow> rows = summarize(results);
  std::ostringstream md;
  md << title << "\n\n"
     << "Saving: SoC-corrected fuel vs baseline on the same corridor, density and seed (paired), in %. "
        "Cells: mean ± sample std (min – max) over seeds.\n\n"
     << tableMarkdown(rows);
  writeFileAtomically(out_dir / "table.md", md.str());
  writeFileAtomically(out_dir / "table.csv", tableCsv(rows));
  return md.str();
}

}  // namespace eco::sweep
