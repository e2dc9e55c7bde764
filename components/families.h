// components/families.h: one Register function per component family, called by register_all.cc.
#pragma once

#include "core/model/registry.h"

namespace netdae::components {

void RegisterRotational(model::Registry& registry);
void RegisterRotationalFriction(model::Registry& registry);
void RegisterTranslational(model::Registry& registry);
void RegisterPowertrain(model::Registry& registry);
void RegisterVehicle(model::Registry& registry);
void RegisterHydraulic(model::Registry& registry);
void RegisterSignal(model::Registry& registry);

}  // namespace netdae::components
