#pragma once
/// The values of `nanoteleop identify scenario --free/--match/--match-by` (docs/identify.md "scenario") parsed into
/// the structs calibration/scenario_fit.h takes, values SI. Each refusal is one config::ScenarioError line naming
/// the option and its text: `--free tip.radius=5 nm:10 nm:8 nm: lower bound (10 nm) must be < upper bound (8 nm)`.

#include <string_view>

#include "calibration/scenario_fit.h"
#include "config/scenario.h"

namespace nanoteleop::apps {

/// "key=initial[:lower:upper]" against the scenario's schema. The key must be a quantity key (not a choice,
/// boolean, text or integer key); values carry units of its dimension ("20 nm"; dimensionless keys take bare
/// numbers); lower < upper, lower ≤ initial ≤ upper, and the key's own rule (e.g. > 0) must hold.
calibration::FreeKey ParseFreeKey(const config::Scenario& scenario, std::string_view text);

/// "SIM=COLUMN[:UNIT[:SIGMA]]", e.g. `force_N=F:nN:0.05` (σ = 0.05 nN) or `tip_force_N=tip_force_N`. UNIT is the
/// data column's unit (empty = SI of the simulated column, whose unit is its name's suffix: _N, _m, _s, _J, _Pa,
/// _V, _Hz); SIGMA is a quantity or a bare number in UNIT.
calibration::MatchSpec ParseMatch(std::string_view text);

/// "SIM[=COLUMN[:UNIT]]", the abscissa (`--match-by`, default time_s=time_s).
calibration::AbscissaSpec ParseMatchBy(std::string_view text);

}  // namespace nanoteleop::apps
