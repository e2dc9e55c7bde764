// tests/unit/netlist/netlist_test_util.h: the unit database, component library and fixture paths
// that the netlist tests share.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "components/register_all.h"
#include "core/netlist/loader.h"
#include "core/units/units.h"

namespace netdae::netlist::testing {

/// The UDUNITS database, loaded once for the whole test binary.
inline const units::UnitSystem& Units() {
  static const std::shared_ptr<const units::UnitSystem> units = units::UnitSystem::Load();
  return *units;
}

/// The full component library.
inline const model::Registry& Library() {
  static const model::Registry registry = components::MakeLibrary();
  return registry;
}

/// A fixture path under tests/data/netlists/.
inline std::string Fixture(const std::string& relative) {
  return std::string(NETDAE_SOURCE_DIR) + "/tests/data/netlists/" + relative;
}

/// Loads netlist text as if it were the file `path`.
inline LoadedModel LoadText(const std::string& text, const std::string& path = "model.json",
                            const LoadOptions& options = {}) {
  return LoadModelFromString(text, path, Library(), Units(), options);
}

/// The formatted message (file:line:col: /pointer: message) of loading `text`, or "no error".
inline std::string LoadError(const std::string& text, const std::string& path = "model.json",
                             const LoadOptions& options = {}) {
  try {
    LoadText(text, path, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace netdae::netlist::testing
