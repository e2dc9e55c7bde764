// tests/unit/components/mechanics_test_util.h: a bench that builds one library component in a
// symbolic context of its own and solves its equations at a numeric point, so mechanical components
// are checked against conservation laws and analytic values before the simulation engine exists.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "components/register_all.h"
#include "core/model/component.h"
#include "core/sym/expr.h"

namespace netdae::mechtest {

/// The whole component library, built once per test binary.
inline const model::Registry& Library() {
  static const model::Registry lib = components::MakeLibrary();
  return lib;
}

/// One component instance ("c") and a numeric point: fixed values for some variables and
/// derivatives, the rest solved from the component's equations by Gauss-Newton. Unknowns the
/// equations leave free (e.g. der(tau) after differentiating a torque balance) may stay free; reading
/// one of them is a test failure.
class Bench {
 public:
  /// Builds `type` with numeric parameter values by local name (the rest at their defaults).
  explicit Bench(const std::string& type, std::map<std::string, double> params = {},
                 std::map<std::string, model::StructuralValue> structural = {})
      : ctx_(std::make_shared<sym::Context>()) {
    model::ComponentContext cc(*ctx_, "c", type, std::move(structural));
    comp_ = Library().Create(type, cc);
    for (const auto& ps : comp_->parameter_specs()) {
      const sym::Expr p = *comp_->ParameterExpr(ps.name);
      auto it = params.find(ps.name);
      params_[p.node()] = it == params.end() ? ps.default_value : it->second;
      if (it != params.end()) params.erase(it);
    }
    for (const auto& [name, value] : params) ADD_FAILURE() << type << " has no parameter '" << name << "'";
  }

  model::Component& component() { return *comp_; }
  sym::Context& ctx() { return *ctx_; }

  /// The variable `local` ("w", "flange_a.tau", or a signal port name).
  sym::Expr Var(const std::string& local) const {
    const auto v = comp_->VariableExpr(local);
    if (!v) {
      ADD_FAILURE() << comp_->type() << " has no variable '" << local << "'";
      return sym::Expr(ctx_->Variable("missing." + local));
    }
    return *v;
  }
  /// der(local), der(der(local)), ...
  sym::Expr Der(const std::string& local, int order = 1) const {
    sym::Expr e = Var(local);
    for (int i = 0; i < order; ++i) e = sym::der(e);
    return e;
  }
  /// The numeric value of a parameter.
  double ParamValue(const std::string& local) const { return params_.at(comp_->ParameterExpr(local)->node()); }

  Bench& Set(const std::string& local, double v) { return SetNode(Var(local), v); }
  Bench& SetDer(const std::string& local, double v, int order = 1) { return SetNode(Der(local, order), v); }
  /// A starting value for an unknown (default 0).
  Bench& Guess(const std::string& local, double v) {
    guess_[Var(local).node()] = v;
    return *this;
  }
  Bench& GuessDer(const std::string& local, double v, int order = 1) {
    guess_[Der(local, order).node()] = v;
    return *this;
  }
  Bench& AtTime(double t) {
    time_ = t;
    return *this;
  }

  /// Solves the equations for every unknown not Set. With `kinematics`, the time derivatives of the
  /// equations that contain no der() are added, as index reduction would, so position constraints
  /// also fix speeds.
  ::testing::AssertionResult Solve(bool kinematics = false) {
    std::vector<sym::Expr> res;
    for (const auto& e : comp_->equations()) res.push_back(e.eq.Residual());
    if (kinematics) {
      const size_t n0 = res.size();
      for (size_t i = 0; i < n0; ++i) {
        std::vector<const sym::Node*> u;
        sym::CollectUnknowns(res[i], u);
        bool has_der = false;
        for (const sym::Node* n : u) has_der = has_der || n->op == sym::Op::kDer;
        if (!has_der) res.push_back(sym::TimeDerivative(res[i]));
      }
    }
    unknowns_.clear();
    std::set<const sym::Node*> seen;
    for (const auto& r : res) {
      std::vector<const sym::Node*> u;
      sym::CollectUnknowns(r, u);
      for (const sym::Node* n : u)
        if (!fixed_.count(n) && seen.insert(n).second) unknowns_.push_back(n);
    }
    const int m = static_cast<int>(res.size()), n = static_cast<int>(unknowns_.size());
    std::vector<std::vector<std::pair<int, sym::Expr>>> jac(m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) {
        const sym::Expr uj(unknowns_[j]);
        if (sym::Depends(res[i], uj)) jac[i].emplace_back(j, sym::Differentiate(res[i], uj));
      }
    solved_.clear();
    for (const sym::Node* u : unknowns_) solved_[u] = guess_.count(u) ? guess_.at(u) : 0.0;
    Eigen::VectorXd r(m);
    Eigen::MatrixXd J(m, n);
    auto eval_all = [&](Eigen::VectorXd& out) {
      for (int i = 0; i < m; ++i) out[i] = EvalLoose(res[i]);
    };
    auto fill_jac = [&] {
      J.setZero();
      for (int i = 0; i < m; ++i)
        for (const auto& [j, d] : jac[i]) J(i, j) = EvalLoose(d);
    };
    // Row scales from the Jacobian, so equations in N and in rad/s weigh alike in the line search.
    Eigen::VectorXd row_scale(m);
    auto fill_scale = [&] {
      for (int i = 0; i < m; ++i) {
        const double s = J.row(i).norm();
        row_scale[i] = s > 0 ? s : 1.0;
      }
    };
    auto merit = [&](const Eigen::VectorXd& rv) { return rv.cwiseQuotient(row_scale).squaredNorm(); };
    auto converged = [&](const Eigen::VectorXd& rv, double tol) {
      for (int i = 0; i < m; ++i) {
        if (!std::isfinite(rv[i])) return false;
        double scale = 1.0;
        for (const auto& [j, d] : jac[i]) scale += std::fabs(J(i, j) * solved_[unknowns_[j]]);
        if (std::fabs(rv[i]) > tol * scale) return false;
      }
      return true;
    };
    // Iterate to round-off (or until no step improves), then judge with a looser tolerance.
    for (int it = 0; it < 200; ++it) {
      eval_all(r);
      fill_jac();
      if (converged(r, 1e-15)) break;
      fill_scale();
      const Eigen::MatrixXd Jr = row_scale.cwiseInverse().asDiagonal() * J;
      const Eigen::VectorXd dx = Jr.completeOrthogonalDecomposition().solve(-r.cwiseQuotient(row_scale));
      const double f0 = merit(r);
      std::vector<double> x0(n);
      for (int j = 0; j < n; ++j) x0[j] = solved_[unknowns_[j]];
      double alpha = 1.0;
      Eigen::VectorXd r1(m);
      bool improved = false;
      for (; alpha > 1e-10; alpha *= 0.5) {
        for (int j = 0; j < n; ++j) solved_[unknowns_[j]] = x0[j] + alpha * dx[j];
        eval_all(r1);
        if (r1.allFinite() && merit(r1) < f0 * (1.0 - 1e-4 * alpha)) {
          improved = true;
          break;
        }
      }
      if (!improved) {
        for (int j = 0; j < n; ++j) solved_[unknowns_[j]] = x0[j];
        break;
      }
    }
    eval_all(r);
    fill_jac();
    if (!converged(r, 1e-9)) {
      std::string msg = comp_->type() + ": Gauss-Newton did not converge; residuals:";
      for (int i = 0; i < m; ++i) msg += " " + std::to_string(r[i]);
      return ::testing::AssertionFailure() << msg;
    }
    // Unknowns in the null space of the (scaled) Jacobian are not determined by the equations.
    Eigen::MatrixXd Js = J;
    for (int j = 0; j < n; ++j)
      if (Js.col(j).norm() > 0) Js.col(j) /= Js.col(j).norm();
    for (int i = 0; i < m; ++i)
      if (Js.row(i).norm() > 0) Js.row(i) /= Js.row(i).norm();
    undetermined_.clear();
    if (n > 0) {
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeFullV);
      const Eigen::VectorXd sv = svd.singularValues();
      int rank = 0;
      for (int k = 0; k < sv.size(); ++k)
        if (sv[k] > 1e-9 * std::max(1.0, sv[0])) ++rank;
      const Eigen::MatrixXd V = svd.matrixV();
      for (int j = 0; j < n; ++j)
        for (int k = rank; k < n; ++k)
          if (std::fabs(V(j, k)) > 1e-6) undetermined_.insert(unknowns_[j]);
    }
    return ::testing::AssertionSuccess();
  }

  double Get(const std::string& local) const { return Value(Var(local)); }
  double GetDer(const std::string& local, int order = 1) const { return Value(Der(local, order)); }
  /// Evaluates any expression at the point; every unknown it reads must be determined.
  double Eval(const sym::Expr& e) const {
    sym::EvalEnv env;
    env.time = time_;
    env.leaf = [this](const sym::Node* n) { return Value(sym::Expr(n)); };
    return sym::Evaluate(e, env);
  }
  /// flange.tau * der(flange.phi) (or f * der(s)): the power a physical port feeds into the component.
  double PortPower(const std::string& port) const {
    const model::Port* p = comp_->FindPort(port);
    if (!p) {
      ADD_FAILURE() << "no port '" << port << "'";
      return NAN;
    }
    return Value(p->through) * Value(sym::der(p->across));
  }

 private:
  Bench& SetNode(const sym::Expr& e, double v) {
    fixed_[e.node()] = v;
    return *this;
  }
  double Value(const sym::Expr& e) const {
    if (e.IsBare()) return e.ConstantValue();
    const sym::Node* n = e.node();
    if (auto it = params_.find(n); it != params_.end()) return it->second;
    if (auto it = fixed_.find(n); it != fixed_.end()) return it->second;
    if (auto it = solved_.find(n); it != solved_.end()) {
      if (undetermined_.count(n)) ADD_FAILURE() << "'" << sym::ToString(e) << "' is not determined by the equations";
      return it->second;
    }
    if (n->op == sym::Op::kVar || n->op == sym::Op::kDer || n->op == sym::Op::kPre || n->op == sym::Op::kParam) {
      ADD_FAILURE() << "no value for '" << sym::ToString(e) << "' (not in the equations and not set)";
      return NAN;
    }
    return Eval(e);
  }
  // During the iteration: no determination check.
  double EvalLoose(const sym::Expr& e) const {
    sym::EvalEnv env;
    env.time = time_;
    env.leaf = [this](const sym::Node* n) {
      if (auto it = params_.find(n); it != params_.end()) return it->second;
      if (auto it = fixed_.find(n); it != fixed_.end()) return it->second;
      if (auto it = solved_.find(n); it != solved_.end()) return it->second;
      ADD_FAILURE() << "no value for '" << sym::ToString(sym::Expr(n)) << "'";
      return 0.0;
    };
    return sym::Evaluate(e, env);
  }

  std::shared_ptr<sym::Context> ctx_;
  std::unique_ptr<model::Component> comp_;
  std::map<const sym::Node*, double> params_, fixed_, guess_, solved_;
  std::vector<const sym::Node*> unknowns_;
  std::set<const sym::Node*> undetermined_;
  double time_ = 0.0;
};

/// |actual - expected| <= rel*(1 + |expected|): the bench solves to round-off, not bit-exactly.
inline ::testing::AssertionResult Near(double actual, double expected, double rel = 1e-12) {
  if (std::fabs(actual - expected) <= rel * (1.0 + std::fabs(expected))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " is not " << expected << " (within " << rel << " relative)";
}

/// Counts of a component for the Modelica balance rule: equations = variables - flows - inputs.
struct Balance {
  int equations = 0, variables = 0, flows = 0, inputs = 0;
};
inline Balance Count(const model::Component& c) {
  Balance b;
  b.equations = static_cast<int>(c.equations().size());
  b.variables = static_cast<int>(c.variable_specs().size());
  for (const auto& p : c.port_specs()) {
    if (model::IsPhysical(p.domain)) ++b.flows;
    if (model::IsInput(p.domain)) ++b.inputs;
  }
  return b;
}

}  // namespace netdae::mechtest
