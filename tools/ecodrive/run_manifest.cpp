#ifdef ECO_HAS_SUMO
#include "run_manifest.hpp"

#include <openssl/evp.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <pugixml.hpp>
#include <sstream>
#include <stdexcept>

#include "cosim/libsumo_sim.hpp"
#include "params/input_file.hpp"
#include "params/vehicle_config.hpp"
#include "scenario_cli.hpp"
#include "sweep_manifest.hpp"

#ifndef ECO_VERSION
#error "ECO_VERSION (git describe at configure time, or the project version) is set by tools/CMakeLists.txt"
#endif

namespace eco::cli {

namespace fs = std::filesystem;
namespace po = boost::program_options;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "ecodrive-run-manifest/1";

// An option's value as JSON, by the types the run's options use.
json optionValue(const po::variable_value& v, const std::string& name) {
  const boost::any& a = v.value();
  if (const auto* s = boost::any_cast<std::string>(&a)) return *s;
  if (const auto* i = boost::any_cast<int>(&a)) return *i;
  if (const auto* d = boost::any_cast<double>(&a)) return *d;
  if (const auto* b = boost::any_cast<bool>(&a)) return *b;
  if (const auto* l = boost::any_cast<std::vector<std::string>>(&a)) return *l;
  throw std::logic_error("run manifest: option --" + name + " has a type the manifest does not write");
}

std::string hexOf(const unsigned char* md, unsigned int n) {
  static const char* kHex = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < n; ++i) {
    hex += kHex[md[i] >> 4];
    hex += kHex[md[i] & 15];
  }
  return hex;
}

json fileEntry(const fs::path& p) { return json{{"path", fs::absolute(p).string()}, {"sha256", sha256OfFile(p)}}; }

// The files a .sumocfg's <input> names under `attribute` (comma or space separated, relative to its folder).
json configFiles(const pugi::xml_node& input, const char* attribute, const fs::path& dir) {
  json list = json::array();
  std::string text = input.child(attribute).attribute("value").as_string();
  for (char& c : text) c = (c == ',') ? ' ' : c;
  std::istringstream is(text);
  for (std::string f; is >> f;) list.push_back(fileEntry(fs::path(f).is_absolute() ? fs::path(f) : dir / f));
  return list;
}

json inputs(const cosim::ScenarioConfig& cfg) {
  json in = json::object();
  const std::string ini = cfg.vehicle_ini.empty() ? params::defaultVehicleIni() : cfg.vehicle_ini;
  params::requireInputFile(ini, "a vehicle parameter file");  // the run's own check, before it is hashed
  in["vehicle_ini"] = fileEntry(ini);
  if (cfg.sumo_port > 0) {
    in["sumocfg"] = nullptr;  // a running SUMO's inputs are not ours to read
    return in;
  }
  const fs::path sumocfg = cosim::resolveSumocfg(cfg);
  in["sumocfg"] = fileEntry(sumocfg);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_file(sumocfg.c_str());
  if (!parsed) throw std::runtime_error(sumocfg.string() + ": not XML (" + parsed.description() + ")");
  const pugi::xml_node input = doc.document_element().child("input");
  const fs::path dir = sumocfg.parent_path();
  in["net"] = configFiles(input, "net-file", dir);
  in["routes"] = configFiles(input, "route-files", dir);
  in["additional"] = configFiles(input, "additional-files", dir);
  // The density's demand file, as the scenario runner picks it.
  const fs::path rou = dir / (sumocfg.stem().string() + "." + cfg.density + ".rou.xml");
  in["density_routes"] = fs::is_regular_file(rou) ? fileEntry(rou) : json();
  return in;
}

}  // namespace

std::string sha256OfFile(const std::string& path) {
  // A device or FIFO (route-files="/dev/zero") would be read without end, a directory as nothing.
  params::requireInputFile(path, "an input file of the run (hashed for its manifest)",
                           std::numeric_limits<std::uintmax_t>::max());
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot read (to hash it for the run's manifest)");
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("OpenSSL: cannot start a SHA-256 digest");
  }
  char buf[1 << 16];
  while (f.read(buf, sizeof buf) || f.gcount() > 0) {
    EVP_DigestUpdate(ctx.get(), buf, static_cast<std::size_t>(f.gcount()));
  }
  if (f.bad()) throw std::runtime_error(path + ": read failed (hashing it for the run's manifest)");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx.get(), md, &n);
  return hexOf(md, n);
}

json runManifest(const po::options_description& desc, const po::variables_map& vm, const cosim::ScenarioConfig& cfg) {
  json options = json::object();
  for (const auto& opt : desc.options()) {
    const std::string name = opt->long_name();
    if (name == "help") continue;
    const auto it = vm.find(name);
    options[name] = (it == vm.end() || it->second.empty()) ? json() : optionValue(it->second, name);
  }
  json m = {{"format", kFormat},           {"ecodrive_version", ECO_VERSION},
            {"sumo_version", cosim::libsumoVersion()},
            {"corridor", cfg.corridor},    {"density", cfg.density},
            {"seed", cfg.seed},            {"controller", cfg.controller},
            {"options", options},          {"inputs", inputs(cfg)}};
  const std::string core = sweep::configCore(m).dump();
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_Digest(core.data(), core.size(), md, &n, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("OpenSSL: SHA-256 of the run's configuration failed");
  }
  m["config_hash"] = hexOf(md, n);
  return m;
}

json manifestOfRunArgs(const Args& args) {
  cosim::ScenarioConfig cfg;
  ScenarioText text;
  po::options_description desc;
  addRunOptions(desc, cfg, text);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  po::notify(vm);
  finishScenarioConfig(cfg, text);
  return runManifest(desc, vm, cfg);
}

void writeRunManifest(const po::options_description& desc, const po::variables_map& vm,
                      const cosim::ScenarioConfig& cfg) {
  if (cfg.out_dir.empty()) return;
  json manifest;
  try {
    manifest = runManifest(desc, vm, cfg);
  } catch (const cosim::ScenarioError&) {
    return;
  }
  const fs::path dir = fs::path(cfg.out_dir) / cfg.controller;
  fs::create_directories(dir);
  const fs::path tmp = dir / (".run.json." + std::to_string(getpid()) + ".partial");
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << manifest.dump(2) << "\n";
    f.close();
    if (!f) throw std::runtime_error((dir / "run.json").string() + ": write failed");
  }
  fs::rename(tmp, dir / "run.json");
}

}  // namespace eco::cli
#endif  // ECO_HAS_SUMO
