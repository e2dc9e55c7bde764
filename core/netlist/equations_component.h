// core/netlist/equations_component.h: the netlist's custom component (type "Equations"): ports,
// variables, parameters and equations written as strings in the netlist instead of C++.
#pragma once

#include <string_view>
#include <utility>
#include <vector>

#include "core/flatten/flat_system.h"
#include "core/model/component.h"
#include "core/netlist/netlist.h"
#include "core/netlist/values.h"
#include "core/units/units.h"

namespace netdae::netlist {

/// A component whose equations are strings in the netlist. Port variables read `flange.phi`,
/// `flange.tau`; a signal port reads as its own name; its own parameters, then the parameters of
/// the enclosing subsystem instance and of the model, are visible by bare name; `time` and `pi` are
/// built in.
class EquationsComponent final : public model::Component {
 public:
  static constexpr std::string_view kType = "Equations";

  /// Declares everything in `def` and parses its equations. Throws netdae::Error located in the
  /// netlist for an unknown domain, a name declared twice, a bad unit or start value, or an
  /// equation that does not parse. `outer` must outlive the constructor only.
  EquationsComponent(model::ComponentContext& ctx, const EquationsDef& def, const units::UnitSystem& units,
                     const Scope& outer);

  /// The values of this component's parameters (qualified name -> binding), for flatten::Overrides.
  const std::vector<std::pair<std::string, flatten::Overrides::ParamBinding>>& bindings() const { return bindings_; }

 private:
  std::vector<std::pair<std::string, flatten::Overrides::ParamBinding>> bindings_;
};

}  // namespace netdae::netlist
