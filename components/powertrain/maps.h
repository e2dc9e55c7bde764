// components/powertrain/maps.h: checks the curve and map tables that powertrain components take as
// structural parameters (lug curves, converter characteristics, fuel maps) and turns them into
// symbolic-context tables, with errors that name the parameter.
#pragma once

#include <string>

#include "core/model/component.h"

namespace netdae::components::mechanics {

/// Adds a curve given as rows [x, y] (x strictly increasing, at least two rows) to the component's
/// symbolic context, held at the end values outside its range; returns the table id.
int AddCurve(const model::ComponentContext& where, const std::string& name, const model::Table& rows);

/// Adds a map in the Modelica CombiTable2D layout: row 0 is [ignored, u2_1, u2_2, ...], each further
/// row is [u1_i, z(u1_i, u2_1), z(u1_i, u2_2), ...], both axes strictly increasing; returns the id.
int AddMap(const model::ComponentContext& where, const std::string& name, const model::Table& table);

}  // namespace netdae::components::mechanics
