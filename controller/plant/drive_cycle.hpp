#pragma once
// Speed-vs-time drive cycles: the EPA and UNECE schedules in data/cycles/, or any CSV file with the
// header time_s,speed_mps (time strictly increasing, speed >= 0).
#include <string>
#include <vector>

namespace eco::plant {

struct DriveCycle {
  std::string name;  // short name or the file's path
  std::string path;  // file it was read from
  std::vector<double> time_s;
  std::vector<double> speed_mps;

  double duration_s() const { return time_s.back() - time_s.front(); }
  // Target speed at time t_s, linear between the samples, clamped at the ends.
  double speedAt(double t_s) const;
  // Distance of the schedule itself (trapezoidal) [m].
  double distance_m() const;
};

// The built-in names ftp75, hwfet, us06, udds, wltc (class 3b), or else a path to a CSV file.
// Throws std::runtime_error naming the file, line and field for a missing or malformed file.
DriveCycle loadDriveCycle(const std::string& name_or_path, const std::string& data_dir);

}  // namespace eco::plant
