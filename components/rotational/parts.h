// components/rotational/parts.h: the registration functions of the rotational family's files,
// called from RegisterRotational (basic.cc) so that families.h keeps one entry per family.
#pragma once

#include "core/model/registry.h"

namespace netdae::components {

/// ElastoBacklash (backlash.cc).
void RegisterRotationalBacklash(model::Registry& registry);
/// IdealGear, LossyGear, IdealPlanetary, BeltPulley (gears.cc).
void RegisterRotationalGears(model::Registry& registry);
/// Flywheel, QuadraticSpeedDependentTorque, ParasiticLoad (loads.cc).
void RegisterRotationalLoads(model::Registry& registry);
/// Angle, speed, acceleration, torque, power and relative sensors (sensors.cc).
void RegisterRotationalSensors(model::Registry& registry);

}  // namespace netdae::components
