#pragma once
// Shift schedule of the automatic transmission: the model's speed/load upshift lines
// (eco::model::upshiftSpeed_mps) with a downshift hysteresis, as a production TCU does. The pedal is the
// model's load, wanted wheel force / eco::model::fullLoadWheelForce_n.
#include "model/vehicle_params.hpp"

namespace eco::plant {

// Gear after one step from gear (0-based) at speed v_mps and pedal (0..1): upshift above the
// upshift line, downshift only below the line of the gear below minus the hysteresis; never an
// engine speed above the maximum.
int nextGear(const model::VehicleParams& p, int gear, float v_mps, float pedal);

}  // namespace eco::plant
