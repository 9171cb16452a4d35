#pragma once
// Shift schedule of the automatic transmission: the model's speed/load upshift lines
// (eco::model::upshiftSpeed_mps) with a downshift hysteresis, as a production TCU does.
#include "model/vehicle_params.hpp"

namespace eco::plant {

// Full-load wheel force [N] at speed v_mps: the best over the gears of the engine's WOT torque
// through gearbox and final drive, engine speed held at or above idle (converter slipping below).
// Pedal = wanted force / this, so that the shift map's load does not depend on the gear engaged
// (a load measured in the current gear would make the map hunt between gears).
float fullLoadWheelForce_n(const model::VehicleParams& p, float v_mps);

// Gear after one step from gear (0-based) at speed v_mps and pedal (0..1): upshift above the
// upshift line, downshift only below the line of the gear below minus the hysteresis; never an
// engine speed above the maximum.
int nextGear(const model::VehicleParams& p, int gear, float v_mps, float pedal);

}  // namespace eco::plant
