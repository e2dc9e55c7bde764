// tests/unit/structure/structure_models.h: incidence structures of small textbook DAEs, shared by
// the structure tests (variables named by constants so the expectations read like the model).
#pragma once

#include <vector>

#include "solver/structure/graph.h"

namespace netdae::structure::testing {

/// A structure plus its derivative links (var_derivative[v] = der(v) or kUnmatched).
struct Model {
  BipartiteGraph graph;
  std::vector<int> var_derivative;
};

/// Cartesian pendulum, first order: der(x) = vx, der(y) = vy, der(vx) = -lambda x,
/// der(vy) = -lambda y - g, x^2 + y^2 = L^2.
namespace pendulum {
inline constexpr int kX = 0, kY = 1, kVx = 2, kVy = 3, kLambda = 4, kDx = 5, kDy = 6, kDvx = 7,
                     kDvy = 8;
inline constexpr int kConstraint = 4;
inline Model Make() {
  Model m{BipartiteGraph(9, {{kDx, kVx}, {kDy, kVy}, {kDvx, kLambda, kX}, {kDvy, kLambda, kY},
                             {kX, kY}}),
          {kDx, kDy, kDvx, kDvy, kUnmatched, kUnmatched, kUnmatched, kUnmatched, kUnmatched}};
  return m;
}
}  // namespace pendulum

/// An inertia driven by a prescribed motion: der(phi) = w, J der(w) = tau, and either
/// w = w_ref(t) (prescribed speed) or phi = phi_ref(t) (prescribed angle).
namespace inertia {
inline constexpr int kPhi = 0, kW = 1, kTau = 2, kDphi = 3, kDw = 4;
inline constexpr int kConstraint = 2;
inline Model Make(bool prescribe_angle) {
  Model m{BipartiteGraph(5, {{kDphi, kW}, {kDw, kTau}, {prescribe_angle ? kPhi : kW}}),
          {kDphi, kDw, kUnmatched, kUnmatched, kUnmatched}};
  return m;
}
}  // namespace inertia

}  // namespace netdae::structure::testing
