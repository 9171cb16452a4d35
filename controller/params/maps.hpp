#pragma once
// Turn the data files of data/ into the uniform lookup tables of VehicleParams. Each function reads
// its files, converts them to SI, scales them as stated, resamples them onto the table's uniform axes
// and throws std::runtime_error naming the file and the column on any inconsistency.
#include <string>

#include "model/vehicle_params.hpp"

namespace eco::params {

// Engine fuel map and torque curves.
//
// The EPA ALPHA points are measured along lines of constant speed (18 speeds for the Honda L15B7).
// Gridding: along each measured speed line, fuel rate is piecewise linear in torque through the
// measured points (duplicates averaged); below the lowest measured torque it follows the straight
// (Willans) line through the two lowest points, above the highest the line through the two highest.
// Between speed lines it is linear in speed; outside the measured speeds the nearest line is used.
// A global or per-speed polynomial was tried and rejected: the enrichment near full load bends the
// lines so much that a quadratic misses points by up to 60 %, while this scheme reproduces every
// measured point exactly.
// Scaling to displacement_l at equal BMEP (same speed): torque and fuel rate both scale with
// displacement_l / source_displacement_l, so BSFC and efficiency at a given BMEP are unchanged.
// WOT: the highest measured torque on each speed line, scaled the same way (a lower bound on the
// real WOT, the packages' own WOT curve is not in the CSV).
// Closed-throttle torque: ADVISOR's JDMA motoring correlation for the Saturn 1.9 L, scaled by
// displacement_l / ct_source_displacement_l (friction and pumping mean effective pressure kept).
struct EngineMapSpec {
  std::string fuel_points_csv;
  double source_displacement_l;
  std::string closed_throttle_csv;
  double ct_source_displacement_l;
  double displacement_l;
  double map_speed_min_radps;
  double map_speed_max_radps;
};
void fillEngineMaps(const EngineMapSpec& spec, model::VehicleParams* p);

// BSG torque limits and efficiency from the ADVISOR Honda Insight map. A machine of
// speed_scale x the shaft speed and torque_scale x the torque at every operating point (same
// normalised point): efficiency kept, power scaled by speed_scale * torque_scale. Then the losses
// are multiplied by loss_scale at every point: motoring eta' = 1 / (1 + k (1/eta - 1)),
// generating eta' = 1 - k (1 - eta), so a 48 V machine's higher losses can be stated as one number.
struct BsgMapSpec {
  std::string efficiency_csv;
  std::string torque_limits_csv;
  double speed_scale;
  double torque_scale;
  double loss_scale;
  double max_speed_radps;  // table axis end (BSG shaft)
};
void fillBsgMaps(const BsgMapSpec& spec, model::VehicleParams* p);

// Battery pack of n_series x n_parallel cells at one temperature of the cell files:
// OCV_pack = n_series OCV_cell, R_pack = n_series / n_parallel R_cell, C_pack = n_parallel C_cell.
// Returns the pack's maximum cell-limited voltage (n_series x cell max voltage) through max_voltage_v.
struct BatterySpec {
  std::string cell_csv;
  std::string capacity_csv;
  double temperature_c;
  int n_series;
  int n_parallel;
};
void fillBattery(const BatterySpec& spec, model::VehicleParams* p, double* max_voltage_v, double* min_voltage_v);

// Torque-converter torque ratio and K factor vs speed ratio from the JDMA table.
void fillTorqueConverter(const std::string& tc_csv, model::VehicleParams* p);

}  // namespace eco::params
