// components/hydraulic/line.h: the lump-size rule for hydraulic lines (ASV paper, section 2.2 and its
// shaft criterion applied to oil; MODELS.md A2 "Lumping"), for choosing hydraulic.Line's structural n.
#pragma once

namespace netdae::components::hydraulic {

/// Longest lump that still resolves f_max: l <= sqrt(beta/rho)/(10*f_max), a tenth of the shortest
/// wavelength of interest at the speed of sound in the oil: 1.27 m at 100 Hz for beta 1.4e9 Pa and
/// rho 870 kg/m^3 (MODELS.md A2's figure). SI units: Pa, kg/m^3, Hz, m.
double MaxLumpLength(double beta, double rho, double f_max);

/// The fewest equal lumps whose length obeys MaxLumpLength for a line of `length` (at least 1).
int LumpCount(double length, double beta, double rho, double f_max);

}  // namespace netdae::components::hydraulic
