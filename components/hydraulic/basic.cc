// components/hydraulic/basic.cc: hydraulic boundaries, capacitance, lumped lines and sensors (Tank,
// PressureSource, FlowSource, ControlVolume, Line, PressureSensor, RelativePressureSensor,
// FlowSensor). Pressures are gauge (tank = 0 Pa); flow q is positive into the component.
#include <cmath>
#include <string>

#include "components/families.h"
#include "components/hydraulic/fluid.h"
#include "components/hydraulic/line.h"
#include "components/hydraulic/parts.h"

namespace netdae::components {

namespace hydraulic {

void HydraulicComponent::Fail(const std::string& name, const std::string& message) const {
  Location w = context().where();
  w.pointer += "/params/" + name;
  throw Error("parameter '" + name + "' of '" + instance() + "' (" + type() + "): " + message, w);
}

double MaxLumpLength(double beta, double rho, double f_max) { return std::sqrt(beta / rho) / (10.0 * f_max); }

int LumpCount(double length, double beta, double rho, double f_max) {
  const double n = std::ceil(length / MaxLumpLength(beta, rho, f_max) - 1e-12);
  return n < 1.0 ? 1 : static_cast<int>(n);
}

}  // namespace hydraulic

namespace {

using hydraulic::HydraulicComponent;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class Tank final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.Tank";
  static constexpr std::string_view kDoc = "Reservoir at a fixed pressure that takes or gives any flow.";
  static constexpr std::string_view kEquations = "port.p = p";
  static constexpr std::string_view kSource = "MODELS.md part C (Tank); Modelica.Fluid.Sources.FixedBoundary";
  explicit Tank(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const Expr p = DeclareParameter("p", 0.0, "Pa", "tank pressure (gauge)");
    const auto& port = DeclarePort("port", Domain::kHydraulic);
    AddEquation(port.across == p);
  }
};

class PressureSource final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.PressureSource";
  static constexpr std::string_view kDoc =
      "Ideal pressure source: parameter p, or input p_in with use_p_in = true (charge pumps, supplies).";
  static constexpr std::string_view kEquations = "port.p = p (use_p_in: port.p = p_in)";
  static constexpr std::string_view kSource =
      "MODELS.md part C (Pressure Source); Modelica.Fluid.Sources.Boundary_pT (p, use_p_in, p_in)";
  explicit PressureSource(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const bool use_p_in = GetBool("use_p_in", false, "true: the pressure comes from the input p_in");
    const auto& port = DeclarePort("port", Domain::kHydraulic);
    if (use_p_in) {
      const auto& p_in = DeclarePort("p_in", Domain::kRealInput, "prescribed pressure [Pa]");
      AddEquation(port.across == p_in.across);
    } else {
      const Expr p = DeclareParameter("p", 1e5, "Pa", "prescribed pressure (gauge)");
      AddEquation(port.across == p);
    }
  }
};

class FlowSource final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.FlowSource";
  static constexpr std::string_view kDoc =
      "Ideal volume-flow source delivering q out of its port into the circuit (parameter, or input q_in).";
  static constexpr std::string_view kEquations = "port.q = -q (use_q_in: port.q = -q_in)";
  static constexpr std::string_view kSource =
      "MODELS.md part C (Flow Source); after Modelica.Fluid.Sources.MassFlowSource_T (use_m_flow_in)";
  explicit FlowSource(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const bool use_q_in = GetBool("use_q_in", false, "true: the flow comes from the input q_in");
    const auto& port = DeclarePort("port", Domain::kHydraulic);
    if (use_q_in) {
      const auto& q_in = DeclarePort("q_in", Domain::kRealInput, "delivered volume flow [m^3/s]");
      AddEquation(port.through == -q_in.across);
    } else {
      const Expr q = DeclareParameter("q", 1e-4, "m^3/s", "delivered volume flow (out of the port)");
      AddEquation(port.through == -q);
    }
  }
};

class ControlVolume final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.ControlVolume";
  static constexpr std::string_view kDoc =
      "Oil volume at one pressure: the capacitance of a node. Connect every line of the node to its port.";
  static constexpr std::string_view kEquations = "p = port.p; (V/beta)*der(p) = port.q";
  static constexpr std::string_view kSource = "MODELS.md part C (ControlVolume); ASV paper eq 4 (the V/beta term)";
  explicit ControlVolume(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const Expr V = DeclareParameter("V", 1e-3, "m^3", "oil volume", model::Positive());
    const Expr beta = DeclareBulkModulus();
    const auto& port = DeclarePort("port", Domain::kHydraulic);
    const Expr p = DeclareVariable("p", "Pa", "pressure of the volume", {.start = 0.0, .nominal = 1e6, .output = true});
    AddEquation(p == port.across);
    AddEquation(V / beta * sym::der(p) == port.through);
  }
};

// T-lumps: half a segment of resistance and inertance at each end, so both ports are inductive (their
// flows are states) and a line joins two capacitive nodes (ControlVolumes, cylinder chambers,
// accumulators) without a constraint between pressure states.
class Line final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.Line";
  static constexpr std::string_view kDoc =
      "Hydraulic line of n equal lumps of laminar resistance, inertance and capacitance (structural n). Both "
      "ends are inductive: connect capacitive nodes (ControlVolume, cylinder chambers, accumulators) to them. "
      "Choose n with the lump-size rule l <= sqrt(beta/rho)/(10*f_max) (hydraulic::LumpCount).";
  static constexpr std::string_view kEquations =
      "l = L/n; A = pi*d^2/4; R = 128*nu*rho*l/(pi*d^4); I = rho*l/A; C = A*l/beta; "
      "q0 = port_a.q, qn = -port_b.q; (I/2)*der(q0) = port_a.p - p1 - (R/2)*q0; "
      "I*der(qk) = pk - p(k+1) - R*qk (k = 1..n-1); (I/2)*der(qn) = pn - port_b.p - (R/2)*qn; "
      "C*der(pk) = q(k-1) - qk (k = 1..n)";
  static constexpr std::string_view kSource =
      "MODELS.md part C (Pipe: volume + inertance rho*L/A + laminar resistance); ASV paper section 2.2 "
      "(equal lumps sized by line length and f_max); Hagen-Poiseuille resistance";
  explicit Line(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const double n_value = GetNumber("n", 1, "number of lumps (>= 1)");
    if (!(n_value >= 1.0) || n_value != std::floor(n_value) || n_value > 10000) Fail("n", "must be a whole number >= 1");
    const int n = static_cast<int>(n_value);
    const Expr L = DeclareParameter("L", 1.0, "m", "length of the line", model::Positive());
    const Expr d = DeclareParameter("d", 0.02, "m", "inner diameter", model::Positive());
    const Expr nu = DeclareParameter("nu", hydraulic::kDefaultNu, "m^2/s", "kinematic viscosity of the oil",
                                     model::NonNegative());
    const Expr beta = DeclareBulkModulus();
    const Expr rho = DeclareDensity();
    const auto& a = DeclarePort("port_a", Domain::kHydraulic);
    const auto& b = DeclarePort("port_b", Domain::kHydraulic);
    const Expr l = L / n;
    const Expr area = M_PI * d * d / 4.0;
    const Expr R = 128.0 * nu * rho * l / (M_PI * d * d * d * d);
    const Expr I = rho * l / area;
    const Expr C = area * l / beta;
    std::vector<Expr> q(n + 1), p(n + 2);
    for (int k = 0; k <= n; ++k)
      q[k] = DeclareVariable("q" + std::to_string(k), "m^3/s", "flow from port_a to port_b in segment " +
                                                                   std::to_string(k),
                             {.start = 0.0, .nominal = 1e-4});
    for (int k = 1; k <= n; ++k)
      p[k] = DeclareVariable("p" + std::to_string(k), "Pa", "pressure of lump " + std::to_string(k),
                             {.start = 0.0, .nominal = 1e6});
    p[0] = a.across;
    p[n + 1] = b.across;
    AddEquation(q[0] == a.through);
    AddEquation(q[n] == -b.through);
    for (int k = 0; k <= n; ++k) {
      const double share = (k == 0 || k == n) ? 0.5 : 1.0;
      AddEquation(share * I * sym::der(q[k]) == p[k] - p[k + 1] - share * R * q[k]);
    }
    for (int k = 1; k <= n; ++k) AddEquation(C * sym::der(p[k]) == q[k - 1] - q[k]);
  }
};

class PressureSensor final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.PressureSensor";
  static constexpr std::string_view kDoc = "Ideal pressure sensor: takes no flow, outputs the port pressure.";
  static constexpr std::string_view kEquations = "port.q = 0; p = port.p";
  static constexpr std::string_view kSource = "Modelica.Fluid.Sensors.Pressure (output p)";
  explicit PressureSensor(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const auto& port = DeclarePort("port", Domain::kHydraulic);
    const auto& p = DeclarePort("p", Domain::kRealOutput, "pressure at the port [Pa]");
    AddEquation(port.through == 0.0);
    AddEquation(p.across == port.across);
  }
};

class RelativePressureSensor final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.RelativePressureSensor";
  static constexpr std::string_view kDoc = "Ideal differential pressure sensor: p_rel = port_a.p - port_b.p.";
  static constexpr std::string_view kEquations = "port_a.q = 0; port_b.q = 0; p_rel = port_a.p - port_b.p";
  static constexpr std::string_view kSource = "Modelica.Fluid.Sensors.RelativePressure (output p_rel)";
  explicit RelativePressureSensor(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const auto& a = DeclarePort("port_a", Domain::kHydraulic);
    const auto& b = DeclarePort("port_b", Domain::kHydraulic);
    const auto& p_rel = DeclarePort("p_rel", Domain::kRealOutput, "pressure difference port_a - port_b [Pa]");
    AddEquation(a.through == 0.0);
    AddEquation(b.through == 0.0);
    AddEquation(p_rel.across == a.across - b.across);
  }
};

class FlowSensor final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.FlowSensor";
  static constexpr std::string_view kDoc =
      "Ideal volume-flow sensor in series: no pressure drop, outputs the flow from port_a to port_b.";
  static constexpr std::string_view kEquations = "port_a.p = port_b.p; port_a.q + port_b.q = 0; q = port_a.q";
  static constexpr std::string_view kSource = "Modelica.Fluid.Sensors.VolumeFlowRate (output V_flow, here q)";
  explicit FlowSensor(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const auto& a = DeclarePort("port_a", Domain::kHydraulic);
    const auto& b = DeclarePort("port_b", Domain::kHydraulic);
    const auto& q = DeclarePort("q", Domain::kRealOutput, "volume flow from port_a to port_b [m^3/s]");
    AddEquation(a.across == b.across);
    AddEquation(a.through + b.through == 0.0);
    AddEquation(q.across == a.through);
  }
};

}  // namespace

void RegisterHydraulic(model::Registry& r) {
  r.Add<Tank>();
  r.Add<PressureSource>();
  r.Add<FlowSource>();
  r.Add<ControlVolume>();
  r.Add<Line>();
  r.Add<PressureSensor>();
  r.Add<RelativePressureSensor>();
  r.Add<FlowSensor>();
  RegisterHydraulicValves(r);
  RegisterHydraulicMachines(r);
  RegisterHydraulicActuators(r);
}

}  // namespace netdae::components
