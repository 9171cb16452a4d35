#pragma once
// The MPC record: every horizon solve of one dp-mpc co-simulation (what DpMpc::step got and what it gave),
// written by the cosim runner (--record-mpc FILE) and read by `ecodrive mpc-replay`, which builds the same
// controller (makeDpMpc) and solves the same problem sequence again on any backend -- e.g. on a CUDA machine
// that has no SUMO -- and compares the commands and the solve times. Controller types only, so `ecodrive`
// reads it with or without SUMO.
//
// Text, one item per line; floats with %.9g (exact for float) and times with %.17g (exact for double):
//   ecodrive-mpc-record 9
//   grid <paper|coarse|NV,...>  horizon_steps <N>  dd <m>  tf <s>  v_max <m/s>  yellow_decel <m/s2>  soc_start <x>
//        gamma <g>  accel_max <m/s2>  lookahead_steps <N>  lookahead_tf <s>  v_min_moving <m/s>
//        corridor_dp <0|1>  corridor_margin <s>  soc_correction_efficiency <x>  late_cost <per s (format 5)>
//        pace_cost <per s (format 8; 0 before)>
//   route <name> <length_m> <dd_m>
//   speed <n>      then n lines: from_m v_max_mps v_min_mps
//   grade <n>      then n lines: from_m grade_rad
//   signals <n>    then n lines: id position_m
//   stops <n>      then n lines: position_m
//   corridor <station> <t_s> <deadline_s (format 5)> <reference_s (format 9)> <n_signals>
//         {<id> <known_until_s> <n_windows> {<start_s> <end_s>}}
//         (the corridor DP solved before the next solve; formats 3, without the corridor DP, and 4, without the
//         trip-time budget, are read too)
//   solve <station> <t_s> <v_mps> <soc> <use_corridor 0|1 (format 4)> <horizon_s> <n_signals>
//         leader <0 | 1 ahead_m gap_m speed_mps accel_mps2 release_s> (format 7: MpcInput::leader)
//         {<id> <n_windows> {<start_s> <end_s>}}
//         -> <status> <feasible> <t_eng_nm> <t_bsg_nm> <v_target_mps> <solve_ms>
//   end <n_solves>   (format 6: the last line; a record without it, or with another count, was cut short and
//         is refused -- a full disk, a killed run)
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "mpc/config.hpp"
#include "mpc/dp_mpc.hpp"
#include "route/route.hpp"

namespace eco::mpcrec {

struct Header {
  // The run's MPC options (the grid line's; backend, cache_dir and record_path are not recorded). The
  // corridor DP is off in a record of format 3, which has no corridor fields.
  mpc::DpMpcConfig config;
  float v_max_mps = 20.0f;  // the speed grid's top
  float soc_start = 0.5f;
  float v_min_moving_mps = dp::DpSettings{}.v_min_moving_mps;
  float soc_correction_efficiency = 0.30f;  // the corridor DP's SoC price
  route::RouteSpec route;

  // The context the recorded MPC was built in, for makeDpMpc with this vehicle.
  mpc::DpMpcContext context(const model::VehicleParams& vehicle) const;
};

// A corridor-DP solve (DpMpc::solveCorridor's arguments).
struct CorridorSolve {
  int station = 0;
  double t_s = 0.0;
  std::vector<dp::CorridorSignal> signals;
  double arrival_deadline_s = dp::kNoDeadline_s;
  double reference_arrival_s = dp::kNoReference_s;  // the reference trip's arrival (format 9; none before)
};

struct Solve {
  std::vector<CorridorSolve> corridor_before;  // corridor-DP solves between the previous solve and this one
  mpc::MpcInput in;
  int status = 0;
  bool feasible = false;
  float t_eng_nm = 0.0f, t_bsg_nm = 0.0f, v_target_mps = 0.0f;
  double solve_ms = 0.0;
};

void writeHeader(std::ostream& o, const Header& h);
void writeCorridor(std::ostream& o, const CorridorSolve& c);
void writeSolve(std::ostream& o, const Solve& s);
// The end marker: the count of solve lines written before it.
void writeEnd(std::ostream& o, long n_solves);

// The largest record read (a run of a day on the paper grid is a few hundred MB).
inline constexpr std::uintmax_t kMaxRecordBytes = std::uintmax_t{4} << 30;

// Reads a whole record; throws std::runtime_error naming the file and line.
void read(const std::string& path, Header* h, std::vector<Solve>* solves);

}  // namespace eco::mpcrec
