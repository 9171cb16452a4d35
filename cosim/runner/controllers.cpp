#include "cosim/runner/controllers.hpp"

#include <algorithm>
#include <cmath>

namespace eco::cosim {
namespace {

constexpr double kLeaderStandstillGap_m = 2.5;
constexpr double kLeaderDecelAssumed_mps2 = 6.0;  // the leader may brake this hard (SUMO's default is 4.5)

class SumoDriverController final : public EgoController {
 public:
  explicit SumoDriverController(const char* name) : name_(name) {}
  const char* name() const override { return name_; }
  ControlOutput step(const ControlInput&) override { return ControlOutput{}; }

 private:
  const char* name_;
};

}  // namespace

double stoppingSpeed(double dist_m, double b_mps2, double dt_s) {
  if (dist_m <= 0.0) return 0.0;
  const double bt = b_mps2 * dt_s;
  return std::max(0.0, -bt + std::sqrt(bt * bt + 2.0 * b_mps2 * dist_m));
}

void capForLeader(const LeaderInfo& leader, double b_mps2, double dt_s, double* v_cmd_mps, std::string* filter) {
  if (!leader.present) return;
  const double vl = leader.speed_mps;
  const double cap =
      stoppingSpeed(leader.gap_m - kLeaderStandstillGap_m + vl * vl / (2.0 * kLeaderDecelAssumed_mps2), b_mps2, dt_s);
  if (cap < *v_cmd_mps) {
    *v_cmd_mps = cap;
    *filter = "leader";
  }
}

std::unique_ptr<EgoController> makeBaselineController() { return std::make_unique<SumoDriverController>("baseline"); }
std::unique_ptr<EgoController> makeGlosaController() { return std::make_unique<SumoDriverController>("glosa"); }

}  // namespace eco::cosim
