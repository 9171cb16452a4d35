#ifdef ECO_HAS_SUMO
#include "oracle_gap.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace eco::cli {

const cosim::RunSummary* oracleRun(const std::vector<cosim::RunSummary>& runs) {
  for (const auto& r : runs) {
    if (r.controller == "oracle" && r.complete) return &r;
  }
  return nullptr;
}

double gapToOracle(const cosim::RunSummary& r, const cosim::RunSummary& oracle) {
  return (r.fuel_corrected_g - oracle.fuel_corrected_g) / oracle.fuel_corrected_g;
}

void writeGapsToOracle(const std::string& out_dir, const std::vector<cosim::RunSummary>& runs) {
  const cosim::RunSummary* oracle = oracleRun(runs);
  if (out_dir.empty() || !oracle) return;
  namespace fs = std::filesystem;
  for (const auto& r : runs) {
    if (!r.complete) continue;
    const fs::path path = fs::path(out_dir) / r.controller / "summary.json";
    std::ifstream in(path);
    nlohmann::ordered_json j;
    try {
      j = nlohmann::ordered_json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(path.string() + ": cannot read it back to add gap_to_oracle: " + e.what());
    }
    j["gap_to_oracle"] = gapToOracle(r, *oracle);
    const fs::path tmp = path.parent_path() / ".summary.json.partial";
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    out.close();
    if (!out) throw std::runtime_error(path.string() + ": write failed (disk full?)");
    fs::rename(tmp, path);
  }
}

}  // namespace eco::cli
#endif  // ECO_HAS_SUMO
