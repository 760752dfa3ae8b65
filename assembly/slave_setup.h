#pragma once
/// Scenario → slave plant and force-curve parameters (cantilever.*, piezo.*, slave.*, force_curve.* keys).

#include "assembly/interaction_setup.h"
#include "config/scenario.h"
#include "simulation/force_curve.h"
#include "simulation/slave_model.h"

namespace nanoteleop::assembly {

struct SlaveSetup {
  InteractionSetup interaction;
  simulation::SlaveParams slave;
  simulation::SlaveModelKind kind = simulation::SlaveModelKind::kQuasiStatic;
  bool cantilever_from_geometry = false;
};

/// Throws config::ScenarioError naming the key for inconsistent combinations (e.g. stiffness and geometry both
/// given, or only part of the geometry).
SlaveSetup BuildSlaveSetup(const config::Scenario& scenario);

/// force_curve.* keys. Throws config::ScenarioError (e.g. end above start).
simulation::ForceCurveParams BuildForceCurveParams(const config::Scenario& scenario);

}  // namespace nanoteleop::assembly
