// components/register_all.cc: the explicit list of every family's Register function (no static
// initializers, so nothing can be dropped by the linker).
#include "components/register_all.h"

#include "components/families.h"

namespace netdae::components {

void RegisterAll(model::Registry& registry) {
  RegisterRotational(registry);
  RegisterRotationalFriction(registry);
  RegisterTranslational(registry);
  RegisterPowertrain(registry);
  RegisterVehicle(registry);
  RegisterHydraulic(registry);
  RegisterSignal(registry);
}

model::Registry MakeLibrary() {
  model::Registry r;
  RegisterAll(r);
  return r;
}

}  // namespace netdae::components
