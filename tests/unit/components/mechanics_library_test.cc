// tests/unit/components/mechanics_library_test.cc: library-wide checks of the mechanical families
// (balanced equation counts, documented and range-valid parameters) and flattening of small
// drivelines built from them (the MSL First example, a loader driveline).
#include <map>
#include <string>
#include <vector>

#include "core/flatten/flat_system.h"
#include "tests/unit/components/mechanics_test_util.h"

namespace netdae::mechtest {
namespace {

// The continuous mechanical components (this family's files and rotational/basic.cc); the event-based
// friction elements are checked where they are written.
const std::vector<std::string>& MechanicalTypes() {
  static const std::vector<std::string> types = {
      "rotational.Fixed", "rotational.Inertia", "rotational.Spring", "rotational.Damper", "rotational.SpringDamper",
      "rotational.Torque", "rotational.ConstantTorque", "rotational.Speed", "rotational.Position",
      "rotational.ConstantSpeed", "rotational.IdealGear", "rotational.LossyGear", "rotational.IdealPlanetary",
      "rotational.BeltPulley", "rotational.Flywheel", "rotational.QuadraticSpeedDependentTorque",
      "rotational.ParasiticLoad", "rotational.AngleSensor", "rotational.SpeedSensor", "rotational.AccSensor",
      "rotational.RelAngleSensor", "rotational.RelSpeedSensor", "rotational.TorqueSensor", "rotational.PowerSensor",
      "translational.Fixed", "translational.Mass", "translational.Spring", "translational.Damper",
      "translational.SpringDamper", "translational.SwitchedSpringDamper", "translational.Force",
      "translational.ConstantForce", "translational.Position", "translational.Speed", "translational.PositionSensor",
      "translational.SpeedSensor", "translational.AccSensor", "translational.RelPositionSensor",
      "translational.RelSpeedSensor", "translational.ForceSensor", "translational.PowerSensor", "powertrain.CVT",
      "powertrain.TorqueConverter", "powertrain.Engine", "vehicle.Wheel", "vehicle.Tire",
      "vehicle.VehicleLongitudinal", "vehicle.OpenDifferential", "vehicle.FinalDrive"};
  return types;
}

// Structural variants that change the equations.
const std::vector<std::pair<std::string, std::map<std::string, model::StructuralValue>>>& Variants() {
  static const std::vector<std::pair<std::string, std::map<std::string, model::StructuralValue>>> v = {
      {"rotational.Speed", {{"exact", true}}},
      {"rotational.Position", {{"exact", true}}},
      {"rotational.QuadraticSpeedDependentTorque", {{"TorqueDirection", false}}},
      {"rotational.LossyGear", {{"regularized", true}}},
      {"translational.Position", {{"exact", true}}},
      {"translational.Speed", {{"exact", true}}},
      {"powertrain.TorqueConverter", {{"useLockUp", false}}},
      {"powertrain.Engine", {{"fuel_map", model::Table{{0, 0, 1000}, {100, 0.001, 0.005}, {200, 0.002, 0.01}}}}},
      {"vehicle.VehicleLongitudinal", {{"useDrawbar", true}}},
  };
  return v;
}

void ExpectBalanced(const std::string& type, std::map<std::string, model::StructuralValue> structural = {}) {
  sym::Context ctx;
  model::ComponentContext cc(ctx, "c", type, std::move(structural));
  const auto comp = Library().Create(type, cc);
  Balance b = Count(*comp);
  // The discrete equations of a mode machine (rotational.LossyGear) count as equations.
  b.equations += static_cast<int>(comp->discrete_equations().size());
  // Modelica's balance rule: each connection supplies one equation per flow, each source one per input.
  EXPECT_EQ(b.equations, b.variables - b.flows - b.inputs)
      << type << ": " << b.equations << " equations, " << b.variables << " variables, " << b.flows << " flows, "
      << b.inputs << " inputs";
}

TEST(MechanicsLibrary, EveryMechanicalComponentIsRegisteredAndBalanced) {
  for (const std::string& type : MechanicalTypes()) {
    ASSERT_NE(Library().Find(type), nullptr) << type;
    ExpectBalanced(type);
  }
  for (const auto& [type, structural] : Variants()) ExpectBalanced(type, structural);
}

TEST(MechanicsLibrary, EveryParameterHasUnitDescriptionAndAValidDefault) {
  for (const std::string& name : MechanicalTypes()) {
    const model::ComponentType* t = Library().Find(name);
    ASSERT_NE(t, nullptr) << name;
    EXPECT_FALSE(t->doc.empty()) << name;
    EXPECT_FALSE(t->equations.empty()) << name;
    EXPECT_FALSE(t->source.empty()) << name;
    sym::Context ctx;
    model::ComponentContext cc(ctx, "c", name);
    const auto comp = t->factory(cc);
    for (const auto& p : comp->parameter_specs()) {
      EXPECT_FALSE(p.unit.empty()) << name << "." << p.name;
      EXPECT_FALSE(p.description.empty()) << name << "." << p.name;
      EXPECT_TRUE(p.range.Contains(p.default_value))
          << name << "." << p.name << " = " << p.default_value << " outside " << p.range.Describe();
    }
    for (const auto& v : comp->variable_specs()) EXPECT_FALSE(v.description.empty()) << name << "." << v.name;
  }
}

class Root final : public model::Component {
 public:
  explicit Root(model::ComponentContext& ctx) : Component(ctx) {}
};

struct Model {
  std::shared_ptr<sym::Context> ctx = std::make_shared<sym::Context>();
  model::ComponentContext rc{*ctx, "", "model"};
  Root root{rc};
  void Add(const std::string& name, const std::string& type, std::map<std::string, model::StructuralValue> s = {}) {
    root.AddChild(Library(), name, type, std::move(s));
  }
};

TEST(MechanicsLibrary, MslFirstExampleFlattensToASquareSystem) {
  // Modelica.Mechanics.Rotational.Examples.First (reference/First.md), numeric values left at defaults.
  Model m;
  m.Add("sine", "signal.Sine");
  m.Add("torque", "rotational.Torque");
  m.Add("inertia1", "rotational.Inertia");
  m.Add("idealGear", "rotational.IdealGear");
  m.Add("inertia2", "rotational.Inertia");
  m.Add("spring", "rotational.Spring");
  m.Add("inertia3", "rotational.Inertia");
  m.Add("damper", "rotational.Damper");
  m.Add("fixed", "rotational.Fixed");
  m.root.Connect({"sine.y", "torque.tau"});
  m.root.Connect({"torque.flange", "inertia1.flange_a"});
  m.root.Connect({"inertia1.flange_b", "idealGear.flange_a"});
  m.root.Connect({"idealGear.flange_b", "inertia2.flange_a"});
  m.root.Connect({"inertia2.flange_b", "spring.flange_a", "damper.flange_a"});
  m.root.Connect({"spring.flange_b", "inertia3.flange_a"});
  m.root.Connect({"damper.flange_b", "fixed.flange"});
  const flatten::FlatSystem flat = flatten::Flatten(m.ctx, m.root, {});
  EXPECT_EQ(flat.variables.size(), flat.equations.size());
  ASSERT_EQ(flat.warnings.size(), 1u);
  EXPECT_EQ(flat.warnings[0], "unconnected physical port 'inertia3.flange_b' (zero tau assumed)");
}

TEST(MechanicsLibrary, LoaderDrivelineFlattensToASquareSystem) {
  // MODELS.md B1 in small: engine, fan, converter, final drive, differential, wheels, vehicle body.
  Model m;
  for (const char* c : {"throttle", "lock", "grade", "payload"}) m.Add(c, "signal.Constant");
  m.Add("engine", "powertrain.Engine");
  m.Add("crank", "rotational.Inertia");
  m.Add("fan", "rotational.ParasiticLoad");
  m.Add("tc", "powertrain.TorqueConverter");
  m.Add("turbine", "rotational.Inertia");
  m.Add("sensor", "rotational.TorqueSensor");
  m.Add("axle", "vehicle.FinalDrive");
  m.Add("diff", "vehicle.OpenDifferential");
  m.Add("wheelL", "vehicle.Wheel");
  m.Add("wheelR", "vehicle.Wheel");
  m.Add("body", "vehicle.VehicleLongitudinal");
  m.root.Connect({"throttle.y", "engine.throttle"});
  m.root.Connect({"lock.y", "tc.lock"});
  m.root.Connect({"grade.y", "body.grade"});
  m.root.Connect({"payload.y", "body.payload"});
  m.root.Connect({"engine.flange", "crank.flange_a"});
  m.root.Connect({"crank.flange_b", "fan.flange", "tc.impeller"});
  m.root.Connect({"tc.turbine", "turbine.flange_a"});
  m.root.Connect({"turbine.flange_b", "sensor.flange_a"});
  m.root.Connect({"sensor.flange_b", "axle.flange_a"});
  m.root.Connect({"axle.flange_b", "diff.flange_in"});
  m.root.Connect({"diff.flange_left", "wheelL.flangeR"});
  m.root.Connect({"diff.flange_right", "wheelR.flangeR"});
  m.root.Connect({"wheelL.flangeT", "wheelR.flangeT", "body.flange"});
  const flatten::FlatSystem flat = flatten::Flatten(m.ctx, m.root, {});
  EXPECT_EQ(flat.variables.size(), flat.equations.size());
  EXPECT_TRUE(flat.warnings.empty()) << flat.warnings.front();
}

}  // namespace
}  // namespace netdae::mechtest
