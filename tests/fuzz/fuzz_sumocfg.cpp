// libFuzzer target: the reader of a user's SUMO scenario (cosim::readSumoConfig for the .sumocfg,
// cosim::setupEgo for the route and additional files it names and the ego's vType file it writes), as a run
// with `--corridor PATH.sumocfg` calls them before SUMO starts.
//
// One input holds a whole scenario, its parts separated by lines "%%" (tests/fuzz/corpus/sumocfg/):
//   ID|TYPE|C      --ego-id, --ego-type ("" = the scenario's 'ego'), C = 1 for dp-mpc (the Krauss copy)
//   %%
//   the .sumocfg   (s.sumocfg)
//   %%
//   a route file   (r.rou.xml)
//   %%
//   an additional file (a.add.xml)
// The parts are written into one scratch folder, so the configuration names them as a user's does (relative
// to its own folder); a missing part is an empty file. Besides no crash and no sanitizer report, the vType
// file ecodrive writes must read back with the ego's vType in it.
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <pugixml.hpp>
#include <string>
#include <vector>

#include "cosim/runner/ego_setup.hpp"
#include "cosim/runner/sumo_config.hpp"
#include "fuzz_input.hpp"

namespace {

// The input's parts, split at lines "%%".
std::vector<std::string> splitParts(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  size_t from = 0;
  for (size_t at; (at = text.find("\n%%\n", from)) != std::string::npos; from = at + 4) {
    parts.push_back(text.substr(from, at - from));
  }
  parts.push_back(text.substr(from));
  return parts;
}

eco::cosim::EgoRequest egoRequest(const std::string& line) {
  eco::cosim::EgoRequest req;
  const size_t a = line.find('|');
  const size_t b = a == std::string::npos ? a : line.find('|', a + 1);
  if (b == std::string::npos) return req;
  req.ego_id = line.substr(0, a);
  req.ego_type = line.substr(a + 1, b - a - 1);
  req.commanded = line.compare(b + 1, std::string::npos, "1") == 0;
  return req;
}

// The scenario's folder, its files replaced by each input; ecodrive's own files go to out/, emptied each time
// so that no input sees the files of the one before.
const std::string& scratchDir() {
  static const std::string dir = [] {
    const std::string d = eco::fuzz::scratchPath(".scenario");
    std::filesystem::create_directories(d);
    return d;
  }();
  std::filesystem::remove_all(dir + "/out");
  return dir;
}

void writePart(const std::vector<std::string>& parts, size_t i, const std::string& path) {
  const std::string& s = i < parts.size() ? parts[i] : std::string();
  eco::fuzz::writeFile(path, reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

// The vType file ecodrive wrote must be XML again and define the type the ego is inserted with.
void checkWrittenType(const eco::cosim::EgoSetup& ego) {
  bool found = ego.additional_files.empty();  // no file: the scenario's own (or SUMO's) vType is used
  for (const std::string& f : ego.additional_files) {
    pugi::xml_document doc;
    if (!doc.load_file(f.c_str())) std::abort();
    const std::string query = "/additional/vType[@id='" + ego.type_id + "']";
    if (ego.type_id.find('\'') == std::string::npos && doc.select_node(query.c_str())) found = true;
  }
  if (!found) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string> parts = splitParts(data, size);
  const std::string& dir = scratchDir();
  writePart(parts, 1, dir + "/s.sumocfg");
  writePart(parts, 2, dir + "/r.rou.xml");
  writePart(parts, 3, dir + "/a.add.xml");
  try {
    const eco::cosim::SumoConfigFile cfg = eco::cosim::readSumoConfig(dir + "/s.sumocfg");
    (void)cfg.number("begin", 0.0);
    (void)cfg.number("step-length", 1.0);
    std::vector<std::string> files = cfg.files("route-files");
    for (const std::string& f : cfg.files("additional-files")) files.push_back(f);
    const eco::cosim::EgoSetup ego = eco::cosim::setupEgo(files, egoRequest(parts[0]), dir + "/out");
    checkWrittenType(ego);
  } catch (const std::exception&) {
  }
  return 0;
}
