// tests/unit/sim/robertson_reference.h: the Robertson problem's high-accuracy solution at the
// output times of SUNDIALS' idaRoberts examples (3-stage Radau IIA, the computation of
// ../shared/reference/SUNDIALS_idaRoberts.md, anchored to Hairer & Wanner at t = 40 and to the Bari
// test set at t = 1e11), shared by the integrator's and the netlist's Robertson tests.
#pragma once

namespace netdae::testdata {

struct RobertsonRow {
  double t, y1, y2, y3;
};

inline constexpr RobertsonRow kRobertsonRadau[] = {
    {0.4, 9.851721138610e-01, 3.386395378975e-05, 1.479402218522e-02},
    {4, 9.055186785843e-01, 2.240475687561e-05, 9.445891665887e-02},
    {40, 7.158270687194e-01, 9.185534764557e-06, 2.841637457459e-01},
    {400, 4.505186684710e-01, 3.222901441674e-06, 5.494781086275e-01},
    {4e3, 1.832022577766e-01, 8.942371252771e-07, 8.167968479863e-01},
    {4e4, 3.898337708545e-02, 1.621768315908e-07, 9.610164607377e-01},
    {4e5, 4.938274520980e-03, 1.984994087954e-08, 9.950617056291e-01},
    {4e6, 5.168096014924e-04, 2.068294491224e-09, 9.994831883302e-01},
    {4e7, 5.203071844121e-05, 2.081335731893e-10, 9.999479690734e-01},
    {4e8, 5.207702103573e-06, 2.083091559415e-11, 9.999947922771e-01},
    {4e9, 5.208276611436e-07, 2.083311716605e-12, 9.999994791703e-01},
    {4e10, 5.208345176799e-08, 2.083338177925e-13, 9.999999479163e-01},
};

}  // namespace netdae::testdata
