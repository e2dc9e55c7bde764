// components/vehicle/vehicle.cc: longitudinal vehicle elements: rolling wheel and slipping tyre
// (rotational hub to translational ground), the vehicle body with grade, rolling resistance and
// payload, an open differential and a final drive (MODELS.md B1/B2). Through variables point in.
#include "components/families.h"
#include "components/rotational/losses.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class Wheel final : public Component {
 public:
  static constexpr std::string_view kType = "vehicle.Wheel";
  static constexpr std::string_view kDoc =
      "Ideal rolling wheel without slip: the hub torque becomes rimpull F = tau/radius on the ground side.";
  static constexpr std::string_view kEquations =
      "flangeR.phi*radius = flangeT.s; 0 = radius*flangeT.f + flangeR.tau; F = -flangeT.f";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.IdealRollingWheel; MODELS.md B2 (2.2) rimpull F_x = T/R, "
      "V_x = R*N";
  explicit Wheel(ComponentContext& ctx) : Component(ctx) {
    const Expr radius = DeclareParameter("radius", 0.8, "m", "rolling radius of the wheel", model::Positive());
    const auto& r = DeclarePort("flangeR", Domain::kRotational, "hub flange");
    const auto& t = DeclarePort("flangeT", Domain::kTranslational, "ground-contact flange (to the vehicle body)");
    const Expr f = DeclareVariable("F", "N", "rimpull, the force pushing the vehicle (= -flangeT.f)", {.output = true});
    AddEquation(r.across * radius == t.across);
    AddEquation(Expr(0.0) == radius * t.through + r.through);
    AddEquation(f == -t.through);
  }
};

class Tire final : public Component {
 public:
  static constexpr std::string_view kType = "vehicle.Tire";
  static constexpr std::string_view kDoc =
      "Tyre with longitudinal slip: traction saturates at mu_pk*F_z (tanh law), so the wheel speed and the "
      "vehicle speed are independent states.";
  static constexpr std::string_view kEquations =
      "w = der(flangeR.phi); v = der(flangeT.s); kappa = (w*radius - v)/max(|v|, v_min); "
      "F = mu_pk*F_z*tanh(kappa/kappa_s); flangeR.tau = radius*F; flangeT.f = -F";
  static constexpr std::string_view kSource = "MODELS.md B2 Vehicle tyre and C Tire (r_w = radius)";
  explicit Tire(ComponentContext& ctx) : Component(ctx) {
    const Expr radius = DeclareParameter("radius", 0.8, "m", "rolling radius (r_w)", model::Positive());
    const Expr mu_pk = DeclareParameter("mu_pk", 0.65, "1", "peak friction coefficient", model::Positive());
    const Expr kappa_s = DeclareParameter("kappa_s", 0.1, "1", "slip at which traction reaches tanh(1) of the peak",
                                          model::Positive());
    const Expr v_min = DeclareParameter("v_min", 0.5, "m/s", "speed floor of the slip definition", model::Positive());
    const auto& r = DeclarePort("flangeR", Domain::kRotational, "hub flange");
    const auto& t = DeclarePort("flangeT", Domain::kTranslational, "ground-contact flange (to the vehicle body)");
    const auto& f_z = DeclarePort("F_z", Domain::kRealInput, "normal load on the tyre [N]");
    const Expr w = DeclareVariable("w", "rad/s", "wheel speed");
    const Expr v = DeclareVariable("v", "m/s", "ground speed of the hub");
    const Expr kappa = DeclareVariable("kappa", "1", "longitudinal slip", {.output = true});
    const Expr f = DeclareVariable("F", "N", "traction force pushing the vehicle (= -flangeT.f)", {.output = true});
    AddEquation(w == sym::der(r.across));
    AddEquation(v == sym::der(t.across));
    AddEquation(kappa == (w * radius - v) / sym::max(sym::abs(v), v_min));
    AddEquation(f == mu_pk * f_z.across * sym::tanh(kappa / kappa_s));
    AddEquation(r.through == radius * f);
    AddEquation(t.through == -f);
  }
};

class VehicleLongitudinal final : public Component {
 public:
  static constexpr std::string_view kType = "vehicle.VehicleLongitudinal";
  static constexpr std::string_view kDoc =
      "Vehicle body in longitudinal motion: mass plus payload, rolling resistance, grade, optional air drag and "
      "drawbar force; the traction force arrives at the flange.";
  static constexpr std::string_view kEquations =
      "s = flange.s; v = der(s); a = der(v); M = m + payload; theta = atan(grade); "
      "F_res = M*g*(f_rr*cos(theta)*tanh(v/v_small) + sin(theta)) + c_air*v*|v| (+ F_drawbar); "
      "M*a = flange.f - F_res";
  static constexpr std::string_view kSource =
      "MODELS.md B2 Vehicle: (m + m_p)*dv/dt = sum F_x - (m + m_p)*g*(f_rr*sgn v + sin grade) - F_drawbar, with "
      "sgn regularized by tanh, the grade given as a slope and the rolling resistance on the normal force";
  explicit VehicleLongitudinal(ComponentContext& ctx) : Component(ctx) {
    const bool use_drawbar = GetBool("useDrawbar", false, "true: an input F_drawbar resists the motion");
    const Expr m = DeclareParameter("m", 23698.0, "kg", "empty vehicle mass", model::Positive());
    const Expr f_rr = DeclareParameter("f_rr", 0.03, "1", "rolling resistance coefficient", model::NonNegative());
    const Expr c_air = DeclareParameter("c_air", 0.0, "N*s^2/m^2", "air drag coefficient (rho*c_d*A/2)",
                                        model::NonNegative());
    const Expr g = DeclareParameter("g", 9.80665, "m/s^2", "gravitational acceleration", model::Positive());
    const Expr v_small = DeclareParameter("v_small", 0.1, "m/s", "speed regularization of the rolling resistance",
                                          model::Positive());
    const auto& flange = DeclarePort("flange", Domain::kTranslational, "traction force from the wheels or tyres");
    const auto& grade = DeclarePort("grade", Domain::kRealInput, "road slope, rise over run (0.1 = 10 % uphill) [1]");
    const auto& payload = DeclarePort("payload", Domain::kRealInput, "payload mass [kg]");
    const Expr s = DeclareVariable("s", "m", "distance travelled", {.output = true});
    const Expr v = DeclareVariable("v", "m/s", "vehicle speed", {.output = true});
    const Expr acc = DeclareVariable("a", "m/s^2", "vehicle acceleration");
    const Expr mass = DeclareVariable("M", "kg", "total mass (vehicle plus payload)");
    const Expr f_res = DeclareVariable("F_res", "N", "total resistance force", {.output = true});
    const Expr theta = sym::atan(grade.across);
    Expr resistance = mass * g * (f_rr * sym::cos(theta) * mechanics::SmoothSign(v, v_small) + sym::sin(theta)) +
                      c_air * v * sym::abs(v);
    if (use_drawbar) {
      const auto& drawbar = DeclarePort("F_drawbar", Domain::kRealInput, "drawbar (pile) force resisting motion [N]");
      resistance = resistance + drawbar.across;
    }
    AddEquation(s == flange.across);
    AddEquation(v == sym::der(s));
    AddEquation(acc == sym::der(v));
    AddEquation(mass == m + payload.across);
    AddEquation(f_res == resistance);
    AddEquation(mass * acc == flange.through - f_res);
  }
};

class OpenDifferential final : public Component {
 public:
  static constexpr std::string_view kType = "vehicle.OpenDifferential";
  static constexpr std::string_view kDoc =
      "Open (equal-torque) differential without losses: the input speed is ratio times the mean wheel speed.";
  static constexpr std::string_view kEquations =
      "flange_in.phi = ratio*(flange_left.phi + flange_right.phi)/2; flange_left.tau = flange_right.tau; "
      "flange_left.tau = -ratio*flange_in.tau/2";
  static constexpr std::string_view kSource = "MODELS.md C Differential and B2 (2.1) T_L = T_R = T_o/2";
  explicit OpenDifferential(ComponentContext& ctx) : Component(ctx) {
    const Expr ratio = DeclareParameter("ratio", 1.0, "1", "input speed over the mean output speed");
    const auto& in = DeclarePort("flange_in", Domain::kRotational, "input (pinion or carrier) flange");
    const auto& left = DeclarePort("flange_left", Domain::kRotational, "left output flange");
    const auto& right = DeclarePort("flange_right", Domain::kRotational, "right output flange");
    AddEquation(in.across == ratio * (left.across + right.across) / 2.0);
    AddEquation(left.through == right.through);
    AddEquation(left.through == -ratio * in.through / 2.0);
  }
};

class FinalDrive final : public Component {
 public:
  static constexpr std::string_view kType = "vehicle.FinalDrive";
  static constexpr std::string_view kDoc =
      "Fixed reduction with one efficiency in both directions of power flow, e.g. a bevel set or a planetary "
      "hub reduction (ring fixed, sun in, carrier out: ratio = 1 + N_ring/N_sun).";
  static constexpr std::string_view kEquations =
      "flange_a.phi = ratio*flange_b.phi; w_a = der(flange_a.phi); 0 = flange_b.tau + ratio*(flange_a.tau - tauLoss); "
      "t = tanh(flange_a.tau*w_a/P_small); tauLoss = flange_a.tau*t*((1 - eta)*(1 + t) + (1/eta - 1)*(1 - t))/2; "
      "lossPower = tauLoss*w_a";
  static constexpr std::string_view kSource =
      "MODELS.md B1/B4 axle (bevel i_b, final drive 15/33/81 -> 6.4, eta 0.95); equations of rotational.LossyGear "
      "with eta_mf1 = eta_mf2 = eta and no bearing friction";
  explicit FinalDrive(ComponentContext& ctx) : Component(ctx) {
    const Expr ratio = DeclareParameter("ratio", 6.4, "1", "reduction ratio (flange_a.phi/flange_b.phi)");
    const Expr eta = DeclareParameter("eta", 1.0, "1", "efficiency, in either direction of power flow",
                                      mechanics::Efficiency());
    const Expr p_small = DeclareParameter(
        "P_small", 1.0, "W", "power-flow regularization: eta applies exactly for |flange_a.tau*w_a| >> P_small",
        model::Positive());
    const auto& a = DeclarePort("flange_a", Domain::kRotational, "input (fast) flange");
    const auto& b = DeclarePort("flange_b", Domain::kRotational, "output (slow) flange");
    const Expr w_a = DeclareVariable("w_a", "rad/s", "angular speed of flange_a");
    const Expr tau_loss = DeclareVariable("tauLoss", "N*m", "torque loss referred to flange_a");
    const Expr loss_power = DeclareVariable("lossPower", "W", "power dissipated in the drive", {.output = true});
    AddEquation(a.across == ratio * b.across);
    AddEquation(w_a == sym::der(a.across));
    AddEquation(Expr(0.0) == b.through + ratio * (a.through - tau_loss));
    AddEquation(tau_loss == mechanics::MeshLossTorque(a.through, w_a, eta, eta, p_small));
    AddEquation(loss_power == tau_loss * w_a);
  }
};

}  // namespace

void RegisterVehicle(model::Registry& r) {
  r.Add<Wheel>();
  r.Add<Tire>();
  r.Add<VehicleLongitudinal>();
  r.Add<OpenDifferential>();
  r.Add<FinalDrive>();
}

}  // namespace netdae::components
