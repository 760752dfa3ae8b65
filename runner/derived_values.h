#pragma once
/// The numbers the `auto` values of a scenario resolve to, for the comments of scenario.resolved.yaml:
///
///     stiffness: auto  # = 0.2 N/m
///
/// The value itself stays `auto` (re-running the file derives the same number again, and a changed material or
/// geometry keeps deriving it); the comment shows what this run used. Only keys whose value is `auto` get a note.
/// Each experiment kind says what its `auto` keys resolve to (ExperimentKind::describe_derived_values); the values
/// themselves come from the builders of assembly/, which are the only code that resolves `auto`.

#include <map>
#include <string>

#include "assembly/slave_setup.h"
#include "config/scenario.h"

namespace nanoteleop::runner {

/// key → "= <value with unit>" (or a short phrase such as "= flat sample").
using DerivedValueNotes = std::map<std::string, std::string>;

/// The notes of every `auto` key the scenario's experiment kind derives. Call after ValidateExperiment (the models
/// are built again here; a scenario that does not validate throws config::ScenarioError).
DerivedValueNotes DescribeDerivedValues(const config::Scenario& scenario);

/// Adds "= `text`" for `key` when the scenario leaves it `auto`.
void NoteIfAuto(const config::Scenario& scenario, DerivedValueNotes& notes, const std::string& key, std::string text);

/// The slave plant's derived values as BuildSlaveSetup resolved them (the materials' elastic constants, Hamaker
/// constant, E*, W, contact angle, neck rupture distance, cantilever stiffness and resonance), shared by every kind
/// that runs the plant.
void NoteSlavePlantValues(const config::Scenario& scenario, const assembly::SlaveSetup& setup,
                          DerivedValueNotes& notes);
/// NoteSlavePlantValues of assembly::BuildSlaveSetup(scenario).
void DescribeSlavePlantValues(const config::Scenario& scenario, DerivedValueNotes& notes);

}  // namespace nanoteleop::runner
