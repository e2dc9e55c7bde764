// solver/structure/sorter.h: the symbolic sorter: alias elimination, index reduction (Pantelides
// and dummy derivatives), BLT, explicit solving and tearing, from a FlatSystem to a Schedule.
#pragma once

#include "core/flatten/flat_system.h"
#include "solver/structure/schedule.h"

namespace netdae::structure {

/// Sorts a flat system. Throws netdae::Error for a structurally singular model, naming the
/// equations that conflict or the variables nothing determines, and what to do about it.
Schedule Sort(const flatten::FlatSystem& flat);

/// The text of equation `i` of a schedule with its origin: "'s1' (rotational.Speed): w = w_ref".
std::string DescribeEquation(const flatten::FlatSystem& flat, const Schedule& schedule, int i);

}  // namespace netdae::structure
