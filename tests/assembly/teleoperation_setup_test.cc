// assembly/teleoperation_setup.h: the operator.touch.* keys reach the touch script, their refusals name the key,
// and the session built from the struct defaults plus every key equals, tick for tick, the session the runner built
// before (the reference touch of session/touch_scenario.h with the scenario's values written over it).
#include "assembly/teleoperation_setup.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "session/session.h"
#include "session/touch_scenario.h"
#include "tests/assembly/scenario_of_kind.h"

namespace nanoteleop::assembly {
namespace {

config::Scenario Teleoperation(const std::vector<std::string>& sets = {}) {
  return test_support::ScenarioOfKind("teleoperation", sets);
}

std::string RefusalOf(const config::Scenario& scenario) {
  try {
    BuildTeleoperationSetup(scenario);
  } catch (const config::ScenarioError& error) {
    return error.what();
  }
  return "";
}

// The runner's path before this builder existed: the reference touch of session/touch_scenario.h from the
// scenario's options, then the scenario's slave, device, operator and controller written over it.
session::SessionParams TouchPathOfBefore(const config::Scenario& scenario) {
  const SlaveSetup setup = BuildSlaveSetup(scenario);
  session::TouchScenarioOptions options;
  options.loop_rate_hz = scenario.GetQuantity("loop.rate");
  options.slave_model = setup.kind;
  options.cantilever_stiffness = setup.slave.cantilever.stiffness;
  options.capillary = scenario.GetBoolean("interaction.capillary.enabled");
  options.seed = static_cast<std::uint64_t>(scenario.GetInteger("run.seed"));
  const double alpha_p_lateral = scenario.GetQuantity("scaling.position_lateral");
  options.scale_factors.slave_meters_per_master_meter =
      Eigen::Vector3d(alpha_p_lateral, alpha_p_lateral, scenario.GetQuantity("scaling.position"));
  options.scale_factors.master_newtons_per_tip_newton = Eigen::Vector3d::Constant(scenario.GetQuantity("scaling.force"));
  session::SessionParams params = session::MakeTouchSessionParams(options);
  params.slave.slave.tip_sample = setup.slave.tip_sample;
  params.slave.slave.cantilever = setup.slave.cantilever;
  params.slave.slave.piezo = setup.slave.piezo;
  params.slave.sensor.normal_spring_constant = setup.slave.cantilever.stiffness;
  auto& device = std::get<teleop::HapticDevice3Params>(params.master.device);
  device.mass = scenario.GetQuantity("master.mass");
  device.damping = scenario.GetQuantity("master.damping");
  device.max_force = scenario.GetQuantity("master.max_force");
  device.coulomb_friction = scenario.GetQuantity("master.coulomb_friction");
  device.encoder_resolution = scenario.GetQuantity("master.encoder_resolution");
  params.master.human.arm_mass = scenario.GetQuantity("operator.mass");
  params.master.human.arm_damping = scenario.GetQuantity("operator.damping");
  params.master.human.arm_stiffness = scenario.GetQuantity("operator.stiffness");
  // The controller was built by the same code, now BuildClosedLoopParams's.
  params.controller = BuildClosedLoopParams(scenario, setup).controller;
  return params;
}

void ExpectSameSamples(const session::SessionSample& a, const session::SessionSample& b) {
  ASSERT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.p_MH, b.p_MH) << "tick " << a.sequence;
  EXPECT_EQ(a.f_H_M, b.f_H_M) << "tick " << a.sequence;
  EXPECT_EQ(a.f_human, b.f_human) << "tick " << a.sequence;
  EXPECT_EQ(a.f_operator_drive, b.f_operator_drive) << "tick " << a.sequence;
  EXPECT_EQ(a.p_ST, b.p_ST) << "tick " << a.sequence;
  EXPECT_EQ(a.p_ST_reference, b.p_ST_reference) << "tick " << a.sequence;
  EXPECT_EQ(a.f_T_S, b.f_T_S) << "tick " << a.sequence;
  EXPECT_EQ(a.f_T_S_measured, b.f_T_S_measured) << "tick " << a.sequence;
  EXPECT_EQ(a.gap_m, b.gap_m) << "tick " << a.sequence;
  EXPECT_EQ(a.clutch_engaged, b.clutch_engaged) << "tick " << a.sequence;
  EXPECT_EQ(a.energy_observed_J, b.energy_observed_J) << "tick " << a.sequence;
}

TEST(TeleoperationSetup, DefaultScenarioGivesTheSessionOfTheTouchPathBitForBit) {
  const config::Scenario scenario = Teleoperation();
  const TeleoperationSetup setup = BuildTeleoperationSetup(scenario);
  const session::SessionParams before = TouchPathOfBefore(scenario);
  const session::SessionParams& now = setup.params;

  // The fields the touch path set itself, compared exactly.
  EXPECT_EQ(now.loop_rate_hz, before.loop_rate_hz);
  EXPECT_EQ(now.seed, before.seed);
  EXPECT_EQ(now.duration_s, before.duration_s);
  EXPECT_EQ(now.initial_p_ST, before.initial_p_ST);
  EXPECT_EQ(now.scaling.scale_factors.slave_meters_per_master_meter,
            before.scaling.scale_factors.slave_meters_per_master_meter);
  EXPECT_EQ(now.scaling.scale_factors.master_newtons_per_tip_newton,
            before.scaling.scale_factors.master_newtons_per_tip_newton);
  ASSERT_EQ(now.master.clutch.size(), before.master.clutch.size());
  for (std::size_t i = 0; i < now.master.clutch.size(); ++i) {
    EXPECT_EQ(now.master.clutch[i].open_s, before.master.clutch[i].open_s) << i;
    EXPECT_EQ(now.master.clutch[i].close_s, before.master.clutch[i].close_s) << i;
  }
  ASSERT_EQ(now.intention.segment_count(), before.intention.segment_count());
  EXPECT_EQ(now.intention.duration(), before.intention.duration());
  for (double t = 0.0; t <= before.intention.duration(); t += 0.01) {
    const teleop::IntentionSample a = now.intention.Sample(t);
    const teleop::IntentionSample b = before.intention.Sample(t);
    EXPECT_EQ(a.position, b.position) << "t = " << t;
    EXPECT_EQ(a.intended_force, b.intended_force) << "t = " << t;
  }
  EXPECT_EQ(now.controller.kind, before.controller.kind);
  EXPECT_EQ(now.controller.force_reflecting.virtual_damping, before.controller.force_reflecting.virtual_damping);
  EXPECT_EQ(now.slave.sensor.normal_spring_constant, before.slave.sensor.normal_spring_constant);
  EXPECT_EQ(setup.duration_s, before.intention.duration());

  // Everything else (struct defaults on both paths) shows in the closed loop: every tick equal.
  session::Session a(now);
  session::Session b(before);
  ASSERT_EQ(a.num_ticks_total(), b.num_ticks_total());
  while (!a.finished()) {
    ASSERT_FALSE(b.finished());
    const session::SessionSample sa = a.Step();
    const session::SessionSample sb = b.Step();
    ExpectSameSamples(sa, sb);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_TRUE(b.finished());
}

TEST(TeleoperationSetup, TouchKeysReachTheScript) {
  const TeleoperationSetup reference = BuildTeleoperationSetup(Teleoperation());
  const TeleoperationSetup changed = BuildTeleoperationSetup(
      Teleoperation({"operator.touch.press_force=0.3 N", "operator.touch.press_hold=1 s",
                     "operator.touch.lateral_offset=-2 mm", "operator.touch.retract_strokes=2",
                     "operator.touch.stroke_duration=3 s"}));
  EXPECT_EQ(changed.params.master.clutch.size(), 2u);
  // Hold, approach, press, press hold, retraction, then each stroke down, hold, up, hold:
  // 0.2 + 0.8 + 1.5 + 1 + 1 + 2·(1 + 0.3 + 3 + 0.2) = 13.5 s (the defaults: 4 + 3·(1 + 0.3 + 2.5 + 0.2) = 16 s).
  EXPECT_DOUBLE_EQ(changed.duration_s, 13.5);
  EXPECT_DOUBLE_EQ(reference.duration_s, 16.0);
  EXPECT_EQ(changed.params.intention.end_position().x(), -2e-3);
  // The press ends at the felt force; the hold keeps it.
  const double press_end_s = 0.2 + 0.8 + 1.5;
  EXPECT_DOUBLE_EQ(changed.params.intention.Sample(press_end_s + 0.5).intended_force, 0.3);
  EXPECT_DOUBLE_EQ(reference.params.intention.Sample(press_end_s + 0.25).intended_force, 0.2);
}

TEST(TeleoperationSetup, RunDurationIsResolvedOrGiven) {
  EXPECT_EQ(BuildTeleoperationSetup(Teleoperation()).params.duration_s, 0.0);  // the session runs the script
  const TeleoperationSetup given = BuildTeleoperationSetup(Teleoperation({"run.duration=2 s"}));
  EXPECT_EQ(given.params.duration_s, 2.0);
  EXPECT_EQ(given.duration_s, 2.0);
}

TEST(TeleoperationSetup, RefusalsNameTheKeyTheValueAndTheRule) {
  EXPECT_EQ(RefusalOf(Teleoperation({"operator.touch.retract_strokes=5000"})),
            "--set: operator.touch.retract_strokes: 5000: must be <= 1000");
  // A session rule the schema does not imply is refused on the key that sets the field.
  EXPECT_EQ(RefusalOf(Teleoperation({"loop.rate=20 kHz"})),
            "--set: loop.rate: 20 kHz: session.loop_rate_hz (20 kHz) must be in (0, 10 kHz]");
}

TEST(TeleoperationSetup, DeviceRatingsReachTheWarmMotorLimit) {
  const session::SessionParams params =
      BuildTeleoperationSetup(Teleoperation({"master.max_force=2.5 N", "master.continuous_force=0.7 N",
                                             "master.thermal_time_constant=12 s"}))
          .params;
  ASSERT_TRUE(params.master.thermal_limit.has_value());
  EXPECT_DOUBLE_EQ(params.master.thermal_limit->peak_force, 2.5);
  EXPECT_DOUBLE_EQ(params.master.thermal_limit->continuous_force, 0.7);
  EXPECT_DOUBLE_EQ(params.master.thermal_limit->time_constant, 12.0);
  EXPECT_EQ(RefusalOf(Teleoperation({"master.max_force=2 N", "master.continuous_force=2.5 N"})),
            "--set: master.continuous_force: 2.5 N: must be <= master.max_force (2 N)");
}

TEST(TeleoperationSetup, DefaultLinkIsPerfectAndSeededByTheRun) {
  const session::SessionParams params = BuildTeleoperationSetup(Teleoperation()).params;
  EXPECT_TRUE(params.link.command.perfect());
  EXPECT_TRUE(params.link.feedback.perfect());
  EXPECT_FALSE(params.link_seed.has_value());
}

TEST(TeleoperationSetup, LinkKeysReachBothDirectionsAndAnOverrideWins) {
  const session::SessionParams params =
      BuildTeleoperationSetup(Teleoperation({"link.delay=20 ms", "link.jitter=5 ms", "link.loss_probability=0.1",
                                             "link.loss_burst_length=3", "link.reorder_probability=0.05",
                                             "link.duplicate_probability=0.02", "link.outages=1 s 0.2 s; 3 s 50 ms",
                                             "link.seed=42", "link.feedback.delay=30 ms",
                                             "link.command.loss_probability=0.2", "link.feedback.outages=none"}))
          .params;
  const teleop::LinkDirectionParams& command = params.link.command;
  const teleop::LinkDirectionParams& feedback = params.link.feedback;
  EXPECT_DOUBLE_EQ(command.delay_s, 0.020);
  EXPECT_DOUBLE_EQ(feedback.delay_s, 0.030);  // the override
  EXPECT_DOUBLE_EQ(command.jitter_s, 0.005);
  EXPECT_DOUBLE_EQ(feedback.jitter_s, 0.005);
  EXPECT_DOUBLE_EQ(command.loss_probability, 0.2);  // the override
  EXPECT_DOUBLE_EQ(feedback.loss_probability, 0.1);
  EXPECT_DOUBLE_EQ(command.loss_burst_length, 3.0);
  EXPECT_DOUBLE_EQ(feedback.loss_burst_length, 3.0);
  EXPECT_DOUBLE_EQ(command.reorder_probability, 0.05);
  EXPECT_DOUBLE_EQ(command.duplicate_probability, 0.02);
  ASSERT_EQ(command.outages.size(), 2u);
  EXPECT_DOUBLE_EQ(command.outages[1].start_s, 3.0);
  EXPECT_DOUBLE_EQ(command.outages[1].duration_s, 0.050);
  EXPECT_TRUE(feedback.outages.empty());  // the override "none"
  ASSERT_TRUE(params.link_seed.has_value());
  EXPECT_EQ(*params.link_seed, 42u);
}

TEST(TeleoperationSetup, LinkRefusalsNameTheKeyInEffect) {
  EXPECT_EQ(RefusalOf(Teleoperation({"link.delay=10 ms", "link.jitter=20 ms"})),
            "--set: link.jitter: 20 ms: must be <= link.delay (10 ms) on the command link: a delay cannot be "
            "negative");
  EXPECT_EQ(RefusalOf(Teleoperation({"link.delay=10 ms", "link.command.jitter=20 ms"})),
            "--set: link.command.jitter: 20 ms: must be <= link.delay (10 ms) on the command link: a delay cannot be "
            "negative");
  EXPECT_EQ(RefusalOf(Teleoperation({"link.loss_probability=1"})),
            "--set: link.loss_probability: 1: must be < 1 (a link that loses everything)");
  EXPECT_EQ(RefusalOf(Teleoperation({"link.loss_burst_length=2", "link.feedback.loss_probability=0.8"})),
            "--set: link.loss_burst_length: 2: must be >= p/(1 - p) = 4 for link.feedback.loss_probability p = 0.8 "
            "on the feedback link");
  EXPECT_EQ(RefusalOf(Teleoperation({"link.feedback.loss_probability=0.8"})), "");  // Bernoulli: any p < 1
  EXPECT_EQ(RefusalOf(Teleoperation({"link.outages=1 s 0.2 s; 3 s"})),
            "--set: link.outages: 1 s 0.2 s; 3 s: outage 2 (\"3 s\") must be two times \"start duration\", e.g. "
            "\"1 s 0.2 s\"");
  EXPECT_EQ(RefusalOf(Teleoperation({"link.command.outages=1 s 0 s"})),
            "--set: link.command.outages: 1 s 0 s: outage 1 must last a time > 0");
  EXPECT_EQ(RefusalOf(Teleoperation({"link.seed=-3"})), "--set: link.seed: -3: must be auto or an integer >= 0");
}

// The safety keys (docs/safety.md): off by default with the SafetyParams defaults; on, every key reaches its field.
TEST(TeleoperationSetup, SafetyKeysReachTheSession) {
  const session::SafetyParams off = BuildTeleoperationSetup(Teleoperation({})).params.safety;
  EXPECT_FALSE(off.enabled);
  const session::SafetyParams on =
      BuildTeleoperationSetup(Teleoperation({"safety.enabled=true", "safety.watchdog_periods=20",
                                             "safety.retract_distance=150 nm", "safety.retract_speed=5 um/s",
                                             "safety.rejoin_force=0.1 N", "safety.rejoin_quiet_time=0.5 s",
                                             "safety.re_enable_at=0.5 s, 2 s",
                                             "safety.emergency_stop_at=0.25 s, 1.5 s"}))
          .params.safety;
  EXPECT_TRUE(on.enabled);
  EXPECT_EQ(on.watchdog_periods, 20);
  EXPECT_DOUBLE_EQ(on.retract_distance, 150e-9);
  EXPECT_DOUBLE_EQ(on.retract_speed, 5e-6);
  EXPECT_DOUBLE_EQ(on.rejoin_force, 0.1);
  EXPECT_DOUBLE_EQ(on.rejoin_quiet_time, 0.5);
  EXPECT_EQ(on.re_enable_at, (std::vector<double>{0.5, 2.0}));
  EXPECT_EQ(on.emergency_stop_at, (std::vector<double>{0.25, 1.5}));
  // The defaults of the schema are those of SafetyParams.
  const session::SafetyParams defaults = BuildTeleoperationSetup(Teleoperation({"safety.enabled=true"})).params.safety;
  const session::SafetyParams code;
  EXPECT_EQ(defaults.watchdog_periods, code.watchdog_periods);
  EXPECT_DOUBLE_EQ(defaults.retract_distance, code.retract_distance);
  EXPECT_DOUBLE_EQ(defaults.retract_speed, code.retract_speed);
  EXPECT_DOUBLE_EQ(defaults.rejoin_force, code.rejoin_force);
  EXPECT_DOUBLE_EQ(defaults.rejoin_quiet_time, code.rejoin_quiet_time);
  EXPECT_TRUE(defaults.re_enable_at.empty());
  EXPECT_TRUE(defaults.emergency_stop_at.empty());
  EXPECT_EQ(RefusalOf(Teleoperation({"safety.enabled=true", "safety.emergency_stop_at=-1 s"})),
            "--set: safety.emergency_stop_at: -1 s: must list times >= 0");
  EXPECT_EQ(RefusalOf(Teleoperation({"safety.enabled=true", "safety.re_enable_at=2 s, 1 s"})),
            "--set: safety.re_enable_at: 2 s, 1 s: re-enable time 2 (\"1 s\") must be above the one before (the list "
            "is strictly ascending)");
  EXPECT_EQ(RefusalOf(Teleoperation({"safety.enabled=true", "safety.re_enable_at=-1 s"})),
            "--set: safety.re_enable_at: -1 s: must list times >= 0");
}

TEST(TeleoperationSetup, RefusesMoreOutagesThanTheLimitInOneShortLine) {
  std::string outages;
  for (std::size_t i = 0; i <= teleop::kMaxLinkOutages; ++i) outages += std::to_string(i) + " ms 0.5 ms; ";
  outages.resize(outages.size() - 2);
  const std::string refusal = RefusalOf(Teleoperation({"link.feedback.outages=" + outages}));
  EXPECT_EQ(refusal, "--set: link.feedback.outages: " + outages.substr(0, 100) + "… (" +
                         std::to_string(outages.size()) +
                         " characters): has 10001 outages; at most 10000 (a longer schedule is a loss process: use "
                         "loss_probability and loss_burst_length)");
}

TEST(TeleoperationSetup, DefaultPassivityIsTheObserverOnly) {
  const session::SessionParams params = BuildTeleoperationSetup(Teleoperation()).params;
  EXPECT_EQ(params.passivity_method, teleop::PassivityMethod::kObserver);
  EXPECT_FALSE(session::MakeSessionPassivityParams(params).controller_enabled);
  const teleop::PassivityParams defaults;
  EXPECT_EQ(params.passivity.max_damping, defaults.max_damping);
  EXPECT_EQ(params.passivity.min_velocity, defaults.min_velocity);
}

TEST(TeleoperationSetup, PassivityKeysReachTheSession) {
  const session::SessionParams params =
      BuildTeleoperationSetup(Teleoperation({"passivity.method=one_port", "passivity.max_damping=20 N*s/m",
                                             "passivity.min_velocity=1e-5 m/s", "passivity.wave_impedance=3 N*s/m"}))
          .params;
  EXPECT_EQ(params.passivity_method, teleop::PassivityMethod::kOnePort);
  EXPECT_TRUE(session::MakeSessionPassivityParams(params).controller_enabled);
  EXPECT_EQ(params.passivity.max_damping, Eigen::Vector3d::Constant(20.0));
  EXPECT_DOUBLE_EQ(params.passivity.min_velocity, 1e-5);
  EXPECT_DOUBLE_EQ(params.wave_impedance, 3.0);
  EXPECT_EQ(teleop::ParsePassivityMethod(teleop::PassivityMethodName(teleop::PassivityMethod::kWaveVariables)),
            teleop::PassivityMethod::kWaveVariables);
}

TEST(TeleoperationSetup, WaveVariablesNeedTheForceReflectingArchitecture) {
  EXPECT_EQ(RefusalOf(Teleoperation({"passivity.method=wave_variables", "controller.architecture=four_channel"})),
            "--set: passivity.method: wave_variables: wave_variables needs controller.architecture = "
            "force_reflecting (position forward, force back), not four_channel");
}

TEST(TeleoperationSetup, ForceFeedbackIsMeasuredByDefaultAndTheLocalModelKeysReachTheSession) {
  const session::SessionParams measured = BuildTeleoperationSetup(Teleoperation()).params;
  EXPECT_EQ(measured.force_feedback, teleop::ForceFeedbackSource::kMeasured);
  EXPECT_TRUE(CalcForceFeedbackWarnings(measured).empty());
  const session::SessionParams model =
      BuildTeleoperationSetup(Teleoperation({"controller.force_feedback=local_model", "controller.local_model.rate=250 Hz",
                                             "controller.local_model.time_constant=50 ms",
                                             "controller.local_model.min_position_spread=2 pm"}))
          .params;
  EXPECT_EQ(model.force_feedback, teleop::ForceFeedbackSource::kLocalModel);
  EXPECT_DOUBLE_EQ(model.local_model.rate_hz, 250.0);
  EXPECT_EQ(session::LocalModelPublishDivider(model), 4);
  EXPECT_DOUBLE_EQ(model.local_model.time_constant_s, 0.050);
  EXPECT_DOUBLE_EQ(model.local_model.min_position_spread_m, 2e-12);
  // auto = the loop rate: a model every tick.
  const session::SessionParams every_tick =
      BuildTeleoperationSetup(Teleoperation({"controller.force_feedback=local_model"})).params;
  EXPECT_EQ(every_tick.local_model.rate_hz, 0.0);
  EXPECT_EQ(session::LocalModelPublishDivider(every_tick), 1);
  // The gradient bound is the lever's k_c along z, an offset only along x and y.
  EXPECT_EQ(session::MakeSessionLocalModelParams(every_tick).max_gradient,
            Eigen::Vector3d(0.0, 0.0, every_tick.slave.slave.cantilever.stiffness));
}

TEST(TeleoperationSetup, LocalModelRefusalsNameTheKeyTheValueAndTheRule) {
  try {
    Teleoperation({"controller.force_feedback=model"});
    ADD_FAILURE() << "accepted";
  } catch (const config::ScenarioError& error) {  // a schema choice: refused as it is set
    EXPECT_EQ(std::string(error.what()), "--set: controller.force_feedback: model: must be one of measured, local_model");
  }
  EXPECT_EQ(RefusalOf(Teleoperation({"controller.force_feedback=local_model", "controller.local_model.rate=2 kHz"})),
            "--set: controller.local_model.rate: 2 kHz: must be <= loop.rate (1 kHz) and divide it (loop.rate/rate "
            "an integer)");
  EXPECT_EQ(RefusalOf(Teleoperation({"controller.force_feedback=local_model", "controller.local_model.rate=300 Hz"})),
            "--set: controller.local_model.rate: 300 Hz: must be <= loop.rate (1 kHz) and divide it (loop.rate/rate "
            "an integer)");
  EXPECT_EQ(RefusalOf(Teleoperation({"controller.force_feedback=local_model", "controller.local_model.rate=1 kHz"})),
            "");
  EXPECT_EQ(RefusalOf(Teleoperation({"controller.force_feedback=local_model",
                                     "controller.architecture=position_position"})),
            "--set: controller.force_feedback: local_model: needs a controller.architecture that reads the tip force "
            "(force_reflecting, four_channel, virtual_coupling); position_position reads none");
  EXPECT_EQ(RefusalOf(Teleoperation({"controller.force_feedback=local_model", "passivity.method=wave_variables"})),
            "--set: controller.force_feedback: local_model: is not used with passivity.method = wave_variables (the "
            "returning wave, not the tip force, sets the master force); use measured");
}

TEST(TeleoperationSetup, LocalModelKeysAreReadOnlyWithTheLocalModel) {
  const config::Scenario measured = Teleoperation({"controller.local_model.rate=100 Hz"});
  measured.ForgetReads();
  BuildTeleoperationSetup(measured);
  const auto unread = [](const config::Scenario& scenario) {
    const std::vector<std::string> keys = scenario.GivenKeysNotRead();
    return std::find(keys.begin(), keys.end(), "controller.local_model.rate") != keys.end();
  };
  EXPECT_TRUE(unread(measured));  // the runner lists it as not used (runner/runner.h)
  const config::Scenario model =
      Teleoperation({"controller.force_feedback=local_model", "controller.local_model.rate=100 Hz"});
  model.ForgetReads();
  BuildTeleoperationSetup(model);
  EXPECT_FALSE(unread(model));
}

TEST(TeleoperationSetup, LocalModelStiffnessBeyondTheColgateSchenkelBoundWarns) {
  // α_f·α_p·k_c = 1e8·1e-6·0.2 N/m = 20 N/m against 2·b_m/T: b_m = 5 mN·s/m at 1 kHz gives 10 N/m (warned), the
  // default master.damping gives far more (silent).
  const session::SessionParams fine =
      BuildTeleoperationSetup(Teleoperation({"controller.force_feedback=local_model"})).params;
  EXPECT_TRUE(CalcForceFeedbackWarnings(fine).empty());
  const session::SessionParams stiff =
      BuildTeleoperationSetup(Teleoperation({"controller.force_feedback=local_model", "master.damping=5e-3 N*s/m"}))
          .params;
  const std::vector<std::string> warnings = CalcForceFeedbackWarnings(stiff);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0],
            "controller.force_feedback = local_model: the rendered model stiffness can reach α_f·α_p·k_c = 20 N/m, "
            "above the Colgate–Schenkel bound 2·b_m/T = 10 N/m of master.damping at loop.rate (docs/models.md "
            "§10.2): the rendered contact can be active; raise master.damping or loop.rate, or lower scaling.force or "
            "scaling.position");
}

}  // namespace
}  // namespace nanoteleop::assembly
