// components/hydraulic/parts.h: the registration functions of the hydraulic family's files, called
// from RegisterHydraulic (basic.cc) so that families.h keeps one entry per family.
#pragma once

#include "core/model/registry.h"

namespace netdae::components {

/// Orifice, VariableOrifice, CheckValve, ReliefValve and Servovalve (valves.cc).
void RegisterHydraulicValves(model::Registry& registry);
/// FixedDisplacementPump, VariableDisplacementPump, HydraulicMotor and LoadSensingPump (machines.cc).
void RegisterHydraulicMachines(model::Registry& registry);
/// DoubleActingCylinder and Accumulator (actuators.cc).
void RegisterHydraulicActuators(model::Registry& registry);

}  // namespace netdae::components
