// components/translational/parts.h: the registration functions of the translational family's files,
// called from RegisterTranslational (basic.cc) so that families.h keeps one entry per family.
#pragma once

#include "core/model/registry.h"

namespace netdae::components {

/// SupportFriction and Brake with stick/slip modes (friction.cc).
void RegisterTranslationalFriction(model::Registry& registry);
/// Position, speed, acceleration, force, power and relative sensors (sensors.cc).
void RegisterTranslationalSensors(model::Registry& registry);

}  // namespace netdae::components
