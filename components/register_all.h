// components/register_all.h: fills a Registry with every component family of the library.
#pragma once

#include "core/model/registry.h"

namespace netdae::components {

/// Registers every library component type (the explicit list lives in register_all.cc).
void RegisterAll(model::Registry& registry);

/// A registry with the whole library.
model::Registry MakeLibrary();

}  // namespace netdae::components
