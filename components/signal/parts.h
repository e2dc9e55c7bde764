// components/signal/parts.h: the registration functions of the signal family's files, called from
// RegisterSignal (sources.cc) so that families.h keeps one entry per family.
#pragma once

#include "core/model/registry.h"

namespace netdae::components {

/// Table1D, Table2D and TimeTable (tables.cc).
void RegisterSignalTables(model::Registry& registry);
/// Add, Sum, Product, Division, Limiter, DeadZone, Switch (math.cc).
void RegisterSignalMath(model::Registry& registry);
/// Integrator, LimIntegrator, Derivative, FirstOrder, SecondOrder, TransferFunction, PID, StateFeedback,
/// SlewRateLimiter / RateLimiter (continuous.cc).
void RegisterSignalContinuous(model::Registry& registry);
/// Threshold comparators, And, Or, Not, Hysteresis, Timer (logic.cc).
void RegisterSignalLogic(model::Registry& registry);
/// Sampler, ZeroOrderHold, UnitDelay (discrete.cc).
void RegisterSignalDiscrete(model::Registry& registry);
/// Sequencer (sequencer.cc).
void RegisterSignalSequencer(model::Registry& registry);
/// LegGait (gait.cc).
void RegisterSignalGait(model::Registry& registry);

}  // namespace netdae::components
