// core/flatten/parameters.h: evaluation of the parameter bindings of a FlatSystem (constants or
// expressions in other parameters) in dependency order, and the check of their declared ranges.
#pragma once

#include <vector>

#include "core/flatten/flat_system.h"

namespace netdae::flatten {

/// The SI value of every parameter (index == sym parameter index), each binding evaluated after the
/// parameters it reads. Throws netdae::Error "parameters depend on each other in a cycle: a -> b -> a"
/// (at the first one's Location) or "parameter 'x' evaluates to inf, not a finite number".
/// Cheap enough to call once per batch case: no string work unless it throws.
std::vector<double> EvaluateParameters(const FlatSystem& flat);

/// Throws netdae::Error "parameter 'J' of 'J1' (rotational.Inertia) must be > 0, got -1" (at the
/// parameter's Location) for the first value outside its declared range. `values` as returned by
/// EvaluateParameters.
void CheckParameterRanges(const FlatSystem& flat, const std::vector<double>& values);

/// "parameter 'J' of 'J1' (rotational.Inertia)", "parameter 'K' of 'leg3'" or "parameter 'J_fw'":
/// how messages name parameter `index`.
std::string DescribeParameter(const FlatSystem& flat, int index);

}  // namespace netdae::flatten
