// components/powertrain/parts.h: the registration functions of the powertrain family's files,
// called from RegisterPowertrain (transmissions.cc) so that families.h keeps one entry per family.
#pragma once

#include "core/model/registry.h"

namespace netdae::components {

/// Engine (engine.cc).
void RegisterPowertrainEngines(model::Registry& registry);

}  // namespace netdae::components
