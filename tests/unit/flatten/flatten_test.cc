// tests/unit/flatten/flatten_test.cc: equation and variable counts of small connected models, nested
// subsystems, and the messages for bad connections.
#include <gtest/gtest.h>

#include "components/register_all.h"
#include "core/flatten/flat_system.h"

namespace netdae::flatten {
namespace {

using model::Component;
using model::ComponentContext;

class Root final : public Component {
 public:
  explicit Root(ComponentContext& ctx) : Component(ctx) {}
};

struct Fixture {
  std::shared_ptr<sym::Context> ctx = std::make_shared<sym::Context>();
  model::Registry lib = components::MakeLibrary();
  ComponentContext rc{*ctx, "", "model"};
  Root root{rc};
};

TEST(Flatten, TwoInertiasAndASpring) {
  Fixture f;
  f.root.AddChild(f.lib, "J1", "rotational.Inertia");
  f.root.AddChild(f.lib, "J2", "rotational.Inertia");
  f.root.AddChild(f.lib, "s", "rotational.Spring");
  f.root.Connect({"J1.flange_b", "s.flange_a"});
  f.root.Connect({"s.flange_b", "J2.flange_a"});
  FlatSystem flat = Flatten(f.ctx, f.root, {});
  // Inertia: 7 variables (phi, w, a, 2 x (phi, tau)), 5 equations; Spring: 6 variables, 4 equations.
  EXPECT_EQ(flat.variables.size(), 7u + 7u + 6u);
  // 5 + 5 + 4 component equations, 2 x 2 connection equations, 2 unconnected flanges (tau = 0).
  EXPECT_EQ(flat.equations.size(), 14u + 4u + 2u);
  EXPECT_EQ(flat.variables.size(), flat.equations.size());
  EXPECT_EQ(flat.num_components, 3);
  ASSERT_EQ(flat.warnings.size(), 2u);
  EXPECT_EQ(flat.warnings[0], "unconnected physical port 'J1.flange_a' (zero tau assumed)");
  EXPECT_GE(flat.FindVariable("J2.w"), 0);
  EXPECT_EQ(flat.parameters[flat.FindParameter("s.c")].binding.ConstantValue(), 1e5);
}

// A subsystem made of an inertia and a spring, exporting the far flange; used twice in a chain,
// nested in a subsystem of its own.
class Stage final : public Component {
 public:
  Stage(ComponentContext& ctx, const model::Registry& lib) : Component(ctx) {
    AddChild(lib, "J", "rotational.Inertia");
    AddChild(lib, "k", "rotational.Spring");
    Connect({"J.flange_b", "k.flange_a"});
    ExportPort("a", "J.flange_a");
    ExportPort("b", "k.flange_b");
  }
};

class TwoStages final : public Component {
 public:
  TwoStages(ComponentContext& ctx, const model::Registry& lib) : Component(ctx) {
    for (const char* n : {"s1", "s2"}) {
      ComponentContext cc(ctx.sym(), ctx.Qualify(n), "Stage");
      AdoptChild(std::make_unique<Stage>(cc, lib));
    }
    Connect({"s1.b", "s2.a"});
    ExportPort("a", "s1.a");
    ExportPort("b", "s2.b");
  }
};

TEST(Flatten, NestedSubsystemsQualifyNamesAndShareExportedPorts) {
  Fixture f;
  ComponentContext cc(*f.ctx, "drive", "TwoStages");
  f.root.AdoptChild(std::make_unique<TwoStages>(cc, f.lib));
  f.root.AddChild(f.lib, "ground", "rotational.Fixed");
  f.root.Connect({"drive.b", "ground.flange"});
  FlatSystem flat = Flatten(f.ctx, f.root, {});
  EXPECT_GE(flat.FindVariable("drive.s2.k.phi_rel"), 0);
  EXPECT_EQ(flat.num_components, 5);
  EXPECT_EQ(flat.variables.size(), flat.equations.size());
  // Only drive.s1.J.flange_a is left open.
  ASSERT_EQ(flat.warnings.size(), 1u);
  EXPECT_EQ(flat.warnings[0], "unconnected physical port 'drive.s1.J.flange_a' (zero tau assumed)");
}

TEST(Flatten, CrossDomainConnectionNamesBothPorts) {
  Fixture f;
  f.root.AddChild(f.lib, "J1", "rotational.Inertia");
  f.root.AddChild(f.lib, "c", "signal.Constant");
  f.root.Connect({"J1.flange_a", "c.y"});
  try {
    Flatten(f.ctx, f.root, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(),
              "cannot connect 'J1.flange_a' (rotational) to 'c.y' (output): ports of different domains");
  }
}

TEST(Flatten, UnknownPortSuggestsTheClosest) {
  Fixture f;
  f.root.AddChild(f.lib, "J1", "rotational.Inertia");
  f.root.AddChild(f.lib, "J2", "rotational.Inertia");
  f.root.Connect({"J1.flange_c", "J2.flange_a"});
  try {
    Flatten(f.ctx, f.root, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(),
              "connection to 'J1.flange_c': 'J1' (rotational.Inertia) has no port 'flange_c' (did you mean "
              "'flange_a'?)");
  }
}

TEST(Flatten, UnconnectedInputIsAnError) {
  Fixture f;
  f.root.AddChild(f.lib, "g", "signal.Gain");
  f.root.AddChild(f.lib, "c", "signal.Constant");
  f.root.Connect({"c.y", "g.u"});
  f.root.AddChild(f.lib, "t", "rotational.Torque");
  try {
    Flatten(f.ctx, f.root, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "input 't.tau' is not connected: connect it to exactly one output");
  }
}

TEST(Flatten, TwoOutputsOnOneInputIsAnError) {
  Fixture f;
  f.root.AddChild(f.lib, "g", "signal.Gain");
  f.root.AddChild(f.lib, "c1", "signal.Constant");
  f.root.AddChild(f.lib, "c2", "signal.Constant");
  f.root.Connect({"c1.y", "g.u", "c2.y"});
  try {
    Flatten(f.ctx, f.root, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(),
              "signal connection connect(c1.y, g.u, c2.y) joins several outputs 'c1.y', 'c2.y': an input takes "
              "exactly one source");
  }
}

TEST(Flatten, UnknownTypeSuggestsTheClosest) {
  Fixture f;
  try {
    f.root.AddChild(f.lib, "J1", "rotational.Inertai");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "unknown component type 'rotational.Inertai' (did you mean 'rotational.Inertia'?)");
  }
}

}  // namespace
}  // namespace netdae::flatten
