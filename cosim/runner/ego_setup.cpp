#include "cosim/runner/ego_setup.hpp"

#include <algorithm>
#include <functional>
#include <memory>
#include <pugixml.hpp>

#include "cosim/runner/scenario.hpp"
#include "cosim/runner/sumo_args.hpp"
#include "params/input_file.hpp"

namespace eco::cosim {
namespace {

namespace fs = std::filesystem;

// SUMO's own vTypes, present in every scenario (SUMO 1.15, MSVehicleControl).
const std::vector<std::string> kSumoBuiltInTypes = {"DEFAULT_VEHTYPE",       "DEFAULT_PEDTYPE",  "DEFAULT_BIKETYPE",
                                                    "DEFAULT_CONTAINERTYPE", "DEFAULT_TAXITYPE", "DEFAULT_RAILTYPE"};
// The vType attributes the Krauss copy keeps (plus every lc* and jm*).
const std::vector<std::string> kKeptAttributes = {
    "vClass",        "length",      "minGap",         "accel", "decel", "emergencyDecel", "apparentDecel",
    "maxSpeed",      "speedFactor", "speedDev",       "tau",   "width", "height",         "color",
    "emissionClass", "guiShape",    "laneChangeModel"};

struct ScenarioXml {
  std::vector<std::unique_ptr<pugi::xml_document>> docs;
  std::vector<std::string> paths;
};

// Route and additional files are read whole (the DOM is about twice the file); a city's demand fits.
constexpr std::uintmax_t kMaxScenarioFileBytes = std::uintmax_t{1} << 30;

ScenarioXml loadAll(const std::vector<std::string>& files) {
  ScenarioXml x;
  for (const auto& f : files) {
    try {
      // pugixml would take a directory's size for its length and a device's for none.
      params::requireInputFile(f, "a SUMO route or additional file", kMaxScenarioFileBytes);
    } catch (const std::runtime_error& e) {
      throw ScenarioError(std::string(e.what()) + " (named by the .sumocfg or --sumo-arg)");
    }
    auto doc = std::make_unique<pugi::xml_document>();
    const pugi::xml_parse_result r = doc->load_file(f.c_str());
    if (!r) {
      throw ScenarioError(f + ": cannot read the scenario's file (" + r.description() + " at byte " +
                          std::to_string(r.offset) + ")");
    }
    x.docs.push_back(std::move(doc));
    x.paths.push_back(f);
  }
  return x;
}

// The first element `tag` (anywhere) whose id is `id`; its file in *file.
pugi::xml_node findById(const ScenarioXml& x, const char* tag, const std::string& id, std::string* file) {
  const std::string query = std::string("//") + tag + "[@id='" + id + "']";
  for (size_t i = 0; i < x.docs.size(); ++i) {
    if (id.find('\'') != std::string::npos) break;  // not expressible in the query; no SUMO id has one either
    const pugi::xpath_node n = x.docs[i]->select_node(query.c_str());
    if (n) {
      *file = x.paths[i];
      return n.node();
    }
  }
  return {};
}

void checkEgoId(const ScenarioXml& x, const std::string& ego_id) {
  if (ego_id.empty()) throw ScenarioError("--ego-id: empty (expected a vehicle id)");
  std::string file;
  for (const char* tag : {"vehicle", "trip", "person", "container"}) {
    if (findById(x, tag, ego_id, &file)) {
      throw ScenarioError("--ego-id " + ego_id + ": " + file + " already has a <" + tag +
                          "> of that id (give another --ego-id)");
    }
  }
  for (size_t i = 0; i < x.docs.size(); ++i) {
    for (const pugi::xpath_node& f : x.docs[i]->select_nodes("//flow")) {
      const std::string prefix = std::string(f.node().attribute("id").value()) + ".";
      if (ego_id.rfind(prefix, 0) == 0) {
        throw ScenarioError("--ego-id " + ego_id + ": " + x.paths[i] + " has a <flow> '" + prefix +
                            "N' whose vehicles may take that id (give another --ego-id)");
      }
    }
  }
}

// ecodrive's own ego vType: the built corridors' 'ego' (sumo_networks/*/NAME.ego.add.xml).
void addBuiltInType(pugi::xml_node parent, const std::string& id) {
  pugi::xml_node t = parent.append_child("vType");
  t.append_attribute("id") = id.c_str();
  for (const auto& [k, v] : std::vector<std::pair<const char*, const char*>>{{"vClass", "passenger"},
                                                                             {"carFollowModel", "EIDM"},
                                                                             {"speedDev", "0"},
                                                                             {"sigmaleader", "0"},
                                                                             {"sigmagap", "0"},
                                                                             {"sigmaerror", "0"},
                                                                             {"color", "1,0,0"}}) {
    t.append_attribute(k) = v;
  }
}

// dp-mpc's Krauss copy of `source` (an empty node: SUMO's default passenger car).
void addKraussCopy(pugi::xml_node parent, const std::string& id, const pugi::xml_node& source) {
  pugi::xml_node t = parent.append_child("vType");
  t.append_attribute("id") = id.c_str();
  t.append_attribute("carFollowModel") = "Krauss";
  t.append_attribute("sigma") = "0";
  for (const pugi::xml_attribute& a : source.attributes()) {
    const std::string k = a.name();
    const bool lc_or_jm = k.rfind("lc", 0) == 0 || k.rfind("jm", 0) == 0;
    if (k != "id" &&
        (lc_or_jm || std::find(kKeptAttributes.begin(), kKeptAttributes.end(), k) != kKeptAttributes.end())) {
      t.append_attribute(a.name()) = a.value();
    }
  }
}

std::string writeTypeFile(const fs::path& file, const std::string& comment,
                          const std::function<void(pugi::xml_node)>& fill) {
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  doc.append_child(pugi::node_comment).set_value((" written by ecodrive: " + comment + " ").c_str());
  fill(doc.append_child("additional"));
  fs::create_directories(file.parent_path());
  if (!doc.save_file(file.c_str(), "    ")) throw ScenarioError(file.string() + ": cannot write the ego's vType");
  return file.string();
}

}  // namespace

EgoSetup setupEgo(const std::vector<std::string>& scenario_files, const EgoRequest& req, const fs::path& dir) {
  const ScenarioXml x = loadAll(scenario_files);
  checkEgoId(x, req.ego_id);
  EgoSetup out;
  std::string file;
  const std::string wanted = req.ego_type.empty() ? "ego" : req.ego_type;
  pugi::xml_node type = findById(x, "vType", wanted, &file);
  const bool sumo_type =
      std::find(kSumoBuiltInTypes.begin(), kSumoBuiltInTypes.end(), wanted) != kSumoBuiltInTypes.end();
  bool built_in = false;
  if (type) {
    out.type_id = wanted;
    out.note = "ego vType '" + wanted + "' from " + file;
  } else if (sumo_type) {
    out.type_id = wanted;
    out.note = "ego vType '" + wanted + "' (SUMO's own)";
  } else if (!req.ego_type.empty()) {
    throw ScenarioError("--ego-type " + req.ego_type + ": no vType of that id in " + joinFileList(scenario_files) +
                        " (expected one of the scenario's vTypes, or a SUMO built-in such as DEFAULT_VEHTYPE)");
  } else {
    built_in = true;
    out.type_id = kBuiltInEgoType;
    out.note = std::string("ego vType '") + kBuiltInEgoType +
               "' (ecodrive's own: the scenario defines no vType 'ego'; --ego-type NAME uses one of its own)";
  }
  if (!req.commanded) {
    if (built_in) {
      out.additional_files.push_back(writeTypeFile(dir / "ego_vtype.add.xml",
                                                   "the ego's vType (cosim/runner/ego_setup.hpp)",
                                                   [&](pugi::xml_node p) { addBuiltInType(p, out.type_id); }));
    }
    return out;
  }
  pugi::xml_document built_in_doc;
  if (built_in) {
    addBuiltInType(built_in_doc, out.type_id);
    type = built_in_doc.first_child();
  }
  const std::string copy_id = (built_in ? std::string("ecodrive_ego") : "ecodrive_" + out.type_id) + "_commanded";
  out.additional_files.push_back(
      writeTypeFile(dir / "ego_commanded.add.xml",
                    "the dp-mpc ego's vType, a Krauss copy of '" + out.type_id + "' (cosim/runner/ego_setup.hpp)",
                    [&](pugi::xml_node p) { addKraussCopy(p, copy_id, type); }));
  out.note += ", commanded as its Krauss copy '" + copy_id + "'";
  out.type_id = copy_id;
  return out;
}

}  // namespace eco::cosim
