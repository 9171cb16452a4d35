#pragma once
// Longitudinal road load: coast-down polynomial plus grade.
#include <math.h>

#include "model/vehicle_params.hpp"

namespace eco::model {

// Resistive force at the wheels [N] at speed v_mps on a road of grade angle grade_rad (uphill > 0).
// The coast-down polynomial applies only while moving; at standstill only gravity acts.
ECO_HD float roadLoadForce_n(const VehicleParams& p, float v_mps, float grade_rad) {
  const float gravity_n = p.mass_kg * p.gravity_mps2 * sinf(grade_rad);
  if (v_mps <= 0.0f) return gravity_n;
  return p.road_load_a_n + p.road_load_b_n_per_mps * v_mps + p.road_load_c_n_per_mps2 * v_mps * v_mps + gravity_n;
}

// Mass that the tractive force accelerates, rotating parts included [kg].
ECO_HD float effectiveMass_kg(const VehicleParams& p) { return p.mass_kg * p.rotating_mass_factor; }

}  // namespace eco::model
