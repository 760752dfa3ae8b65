#include "liveview/run_frames.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "assembly/pushing_setup.h"
#include "assembly/slave_setup.h"
#include "assembly/teleoperation_setup.h"
#include "common/csv_table.h"
#include "common/error.h"
#include "config/scenario.h"
#include "config/scenario_schema.h"
#include "runner/experiment_kinds.h"

namespace nanoteleop::liveview {
namespace {

namespace fs = std::filesystem;

// A logged column and the frame field it fills. The names are those of the run kinds' log.csv (docs/run.md).
struct FrameColumn {
  const char* name;
  double* (*field)(live::LiveFrame& frame);
};

constexpr FrameColumn kFrameColumns[] = {
    // teleoperation (runner/teleoperation.cc)
    {"master_position_m", [](live::LiveFrame& f) { return &f.sample.p_MH[2]; }},
    {"master_position_x_m", [](live::LiveFrame& f) { return &f.sample.p_MH[0]; }},
    {"master_position_y_m", [](live::LiveFrame& f) { return &f.sample.p_MH[1]; }},
    {"master_force_N", [](live::LiveFrame& f) { return &f.sample.f_H_M[2]; }},
    {"master_force_x_N", [](live::LiveFrame& f) { return &f.sample.f_H_M[0]; }},
    {"master_force_y_N", [](live::LiveFrame& f) { return &f.sample.f_H_M[1]; }},
    {"operator_force_N", [](live::LiveFrame& f) { return &f.sample.f_human[2]; }},
    {"slave_position_m", [](live::LiveFrame& f) { return &f.sample.p_ST[2]; }},
    {"slave_position_x_m", [](live::LiveFrame& f) { return &f.sample.p_ST[0]; }},
    {"slave_position_y_m", [](live::LiveFrame& f) { return &f.sample.p_ST[1]; }},
    {"slave_reference_m", [](live::LiveFrame& f) { return &f.sample.p_ST_reference[2]; }},
    {"slave_reference_x_m", [](live::LiveFrame& f) { return &f.sample.p_ST_reference[0]; }},
    {"slave_reference_y_m", [](live::LiveFrame& f) { return &f.sample.p_ST_reference[1]; }},
    {"tip_force_N", [](live::LiveFrame& f) { return &f.sample.f_T_S[2]; }},
    {"tip_force_x_N", [](live::LiveFrame& f) { return &f.sample.f_T_S[0]; }},
    {"tip_force_y_N", [](live::LiveFrame& f) { return &f.sample.f_T_S[1]; }},
    {"tip_force_measured_N", [](live::LiveFrame& f) { return &f.sample.f_T_S_measured[2]; }},
    {"gap_m", [](live::LiveFrame& f) { return &f.sample.gap_m; }},
    {"deflection_m", [](live::LiveFrame& f) { return &f.sample.deflection_m; }},
    {"energy_observed_J", [](live::LiveFrame& f) { return &f.sample.energy_observed_J[2]; }},
    // particle_pushing (runner/particle_pushing.cc)
    {"master_x_m", [](live::LiveFrame& f) { return &f.sample.p_MH[0]; }},
    {"master_y_m", [](live::LiveFrame& f) { return &f.sample.p_MH[1]; }},
    {"master_z_m", [](live::LiveFrame& f) { return &f.sample.p_MH[2]; }},
    {"tip_x_m", [](live::LiveFrame& f) { return &f.sample.p_ST[0]; }},
    {"tip_y_m", [](live::LiveFrame& f) { return &f.sample.p_ST[1]; }},
    {"particle_x_m", [](live::LiveFrame& f) { return &f.sample.p_PS[0]; }},
    {"particle_y_m", [](live::LiveFrame& f) { return &f.sample.p_PS[1]; }},
    {"push_force_N", [](live::LiveFrame& f) { return &f.sample.push_force_N; }},
    {"fixture_force_x_N", [](live::LiveFrame& f) { return &f.sample.f_fixture_M[0]; }},
    {"fixture_force_y_N", [](live::LiveFrame& f) { return &f.sample.f_fixture_M[1]; }},
    {"tip_path_deviation_m", [](live::LiveFrame& f) { return &f.sample.fixture_deviation_m; }},
    {"energy_observed_x_J", [](live::LiveFrame& f) { return &f.sample.energy_observed_J[0]; }},
    {"energy_observed_y_J", [](live::LiveFrame& f) { return &f.sample.energy_observed_J[1]; }},
    // force curves (runner/force_curve_experiment.cc)
    {"piezo_position_m", [](live::LiveFrame& f) { return &f.sample.p_ST[2]; }},
    {"force_N", [](live::LiveFrame& f) { return &f.sample.f_T_S[2]; }},
};

// The contact state of each frame as a live session classifies its ticks (live::ClassifyContact), from the logged
// flags (or, without a contact_state column, a repulsive tip force).
void DeriveContactStates(std::vector<live::LiveFrame>& frames, bool logged_contact) {
  double entered_s = -INFINITY;
  bool was_in_contact = false;
  for (live::LiveFrame& f : frames) {
    session::SessionSample& s = f.sample;
    if (!logged_contact) s.in_contact = s.f_T_S[2] > 0.0;
    const bool in_contact = s.in_contact || s.neck_formed;
    if (in_contact && !was_in_contact) entered_s = s.time_s;
    was_in_contact = in_contact;
    f.contact = live::ClassifyContact(s, s.time_s - entered_s);
  }
}

// The scene as the run's builders resolved it (assembly/: the keys are read there and nowhere else). A session
// kind also gives its z scales.
struct RunScene {
  SceneDescription scene;
  double force_scale = 0.0;
  double position_scale = 0.0;
};

RunScene ReadScene(const config::Scenario& scenario, const fs::path& dir) {
  RunScene run;
  SceneDescription& scene = run.scene;
  // The title as the run's summary names it, else the directory's name.
  scene.title = dir.filename().string();
  std::ifstream summary_file(dir / "summary.json");
  if (summary_file) {
    const nlohmann::json summary = nlohmann::json::parse(summary_file, nullptr, /*allow_exceptions=*/false);
    if (summary.is_object() && summary.contains("experiment_name") && summary["experiment_name"].is_string()) {
      scene.title = summary["experiment_name"].get<std::string>();
    }
  }
  const std::string title = scene.title;
  scene = DescribeScene(scenario);
  scene.title = title;
  if (runner::FindExperimentKind(scenario).replays_operator_input) {  // a session: its scaling
    const assembly::SlaveSetup slave = assembly::BuildSlaveSetup(scenario);
    const scaling::ScaleFactors& scales = assembly::BuildClosedLoopParams(scenario, slave).scaling.scale_factors;
    run.force_scale = scales.master_newtons_per_tip_newton.z();
    run.position_scale = scales.slave_meters_per_master_meter.z();
  }
  return run;
}

}  // namespace

SceneDescription DescribeScene(const config::Scenario& scenario) {
  SceneDescription scene;
  const assembly::SlaveSetup slave = assembly::BuildSlaveSetup(scenario);
  scene.tip_radius_m = slave.slave.tip_sample.interaction.van_der_waals.tip_radius;
  scene.cantilever_stiffness_N_per_m = slave.slave.cantilever.stiffness;  // as resolved (auto: from the geometry)
  if (runner::FindExperimentKind(scenario).name == "particle_pushing") {
    const assembly::PushingSetup setup = assembly::BuildPushingSetup(scenario);
    scene.particle_radius_m = setup.model.particle_radius;
    if (setup.params.master.path_fixture_enabled) {
      for (const Eigen::Vector2d& p : setup.fixture_line) scene.fixture_path_m.push_back({p.x(), p.y()});
    }
  }
  return scene;
}

RunFrames ReadRunFrames(const std::string& dir) {
  const fs::path base(dir);
  const std::string log_path = (base / "log.csv").string();
  if (!fs::is_directory(base)) throw common::IoError(dir + ": not a run directory (nanoteleop run --out DIR writes one)");
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile((base / "scenario.resolved.yaml").string());

  const common::CsvTable table = common::ReadCsvTable(log_path);
  for (const char* needed : {"time_s", "gap_m"}) {
    if (!table.Find(needed)) {
      throw common::ValidationError(log_path + ": column " + needed + " is missing (columns: " + table.ColumnList() +
                                    "); the view shows the logs of teleoperation, particle-pushing and force-curve "
                                    "runs");
    }
  }
  if (table.rows() == 0) throw common::ValidationError(log_path + ": no rows; nothing to show");

  RunFrames run;
  run.recorded.source = dir;
  const RunScene scene = ReadScene(scenario, base);
  run.scene = scene.scene;
  std::vector<live::LiveFrame>& frames = run.recorded.frames;
  frames.resize(table.rows());
  const double force_scale = scene.force_scale;
  const double position_scale = scene.position_scale;
  const std::vector<double>& time = table.numeric[*table.Find("time_s")];
  for (std::size_t row = 0; row < frames.size(); ++row) {
    live::LiveFrame& f = frames[row];
    f.sample.time_s = time[row];
    f.sample.sequence = row;
    f.force_scale = force_scale;
    f.position_scale = position_scale;
    f.finished = row + 1 == frames.size();
  }
  if (const std::optional<std::size_t> column = table.Find("sequence")) {
    for (std::size_t row = 0; row < frames.size(); ++row) {
      frames[row].sample.sequence = static_cast<std::uint64_t>(table.numeric[*column][row]);
    }
  }
  for (const FrameColumn& mapping : kFrameColumns) {
    const std::optional<std::size_t> column = table.Find(mapping.name);
    if (!column) continue;
    for (std::size_t row = 0; row < frames.size(); ++row) *mapping.field(frames[row]) = table.numeric[*column][row];
  }
  const std::optional<std::size_t> contact = table.Find("contact_state");
  const std::optional<std::size_t> neck = table.Find("neck_formed");
  const std::optional<std::size_t> clutch = table.Find("clutch_engaged");
  for (std::size_t row = 0; row < frames.size(); ++row) {
    session::SessionSample& s = frames[row].sample;
    if (contact) s.in_contact = table.numeric[*contact][row] != 0.0;
    if (neck) s.neck_formed = table.numeric[*neck][row] != 0.0;
    if (clutch) {
      s.clutch_engaged = table.numeric[*clutch][row] != 0.0;
      frames[row].clutch_open = !s.clutch_engaged;
    }
  }
  DeriveContactStates(frames, contact.has_value());
  for (std::size_t row = 1; row < frames.size(); ++row) {
    if (!(frames[row].sample.time_s >= frames[row - 1].sample.time_s)) {
      throw common::ValidationError(log_path + ": time_s must not decrease (row " + std::to_string(row + 1) + ")");
    }
  }
  return run;
}

}  // namespace nanoteleop::liveview
