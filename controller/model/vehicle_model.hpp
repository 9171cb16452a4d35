#pragma once
// The whole vehicle and powertrain model, for callers that want all of it.
#include "model/battery.hpp"
#include "model/bsg.hpp"
#include "model/driveline.hpp"
#include "model/engine.hpp"
#include "model/road_load.hpp"
#include "model/spatial_step.hpp"
#include "model/torque_converter.hpp"
