#include "config/scenario_schema.h"

namespace nanoteleop::config {
namespace {

namespace d = common::dimensions;

KeySpec Quantity(std::string key, common::Dimension dimension, ValueRule rule, std::string default_value,
                 std::string doc, bool auto_allowed = false) {
  return KeySpec{std::move(key), ValueKind::kQuantity, dimension, rule, std::move(default_value), auto_allowed, {},
                 std::move(doc)};
}

KeySpec Auto(std::string key, common::Dimension dimension, ValueRule rule, std::string doc) {
  return Quantity(std::move(key), dimension, rule, "auto", std::move(doc), true);
}

KeySpec Boolean(std::string key, bool default_value, std::string doc) {
  return KeySpec{std::move(key), ValueKind::kBoolean, {}, ValueRule::kAny, default_value ? "true" : "false", false,
                 {}, std::move(doc)};
}

KeySpec Choice(std::string key, std::vector<std::string> choices, std::string doc) {
  std::string default_value = choices.front();
  return KeySpec{std::move(key), ValueKind::kChoice, {}, ValueRule::kAny, std::move(default_value), false,
                 std::move(choices), std::move(doc)};
}

KeySpec Text(std::string key, std::string default_value, std::string doc) {
  return KeySpec{std::move(key), ValueKind::kText, {}, ValueRule::kAny, std::move(default_value), false, {},
                 std::move(doc)};
}

KeySpec FilePath(std::string key, std::string default_value, std::string doc) {
  KeySpec spec = Text(std::move(key), std::move(default_value), std::move(doc));
  spec.file_path = true;
  return spec;
}

KeySpec Integer(std::string key, ValueRule rule, std::string default_value, std::string doc) {
  return KeySpec{std::move(key), ValueKind::kInteger, {}, rule, std::move(default_value), false, {}, std::move(doc)};
}

// The link emulator's keys (teleop/link_emulator.h, docs/models.md §10.5): the shared value `link.<name>` and its
// per-direction overrides `link.command.<name>`, `link.feedback.<name>` (auto = the shared value).
void AppendLinkKeys(std::vector<KeySpec>& schema) {
  struct LinkKey {
    const char* name;
    common::Dimension dimension;
    ValueRule rule;
    const char* default_value;
    const char* doc;
  };
  static const LinkKey kLinkKeys[] = {
      {"delay", d::kTime, ValueRule::kNonNegative, "0 s", "One-way base delay of the link, in simulated time."},
      {"jitter", d::kTime, ValueRule::kNonNegative, "0 s",
       "Half-width of the uniform spread of the delay (each message takes delay ± jitter); must be <= the delay."},
      {"loss_probability", d::kDimensionless, ValueRule::kUnitInterval, "0",
       "Stationary probability that a message is lost, in [0, 1)."},
      {"loss_burst_length", d::kDimensionless, ValueRule::kPositive, "1",
       "Mean number of consecutive losses of the Gilbert–Elliott chain, >= 1 (1 = independent, Bernoulli losses); "
       "when > 1 it must be >= p/(1 − p) for the loss probability p."},
      {"reorder_probability", d::kDimensionless, ValueRule::kUnitInterval, "0",
       "Probability that a message skips the delay and overtakes those in flight (netem's reorder)."},
      {"duplicate_probability", d::kDimensionless, ValueRule::kUnitInterval, "0",
       "Probability that a message is sent twice (the copy with its own delay draw)."},
  };
  for (const LinkKey& k : kLinkKeys) {
    schema.push_back(Quantity(std::string("link.") + k.name, k.dimension, k.rule, k.default_value, k.doc));
  }
  schema.push_back(Text("link.outages", "none",
                        "Intervals in which the link carries nothing: pairs \"start duration\" of times separated by "
                        "';', e.g. \"1 s 0.2 s; 3 s 50 ms\" (start >= 0, duration > 0; any order, overlaps joined; at most "
                        "10000); none = no outage."));
  schema.push_back(Text("link.seed", "auto",
                        "Seed of the link's delivery schedule (each direction draws its own substream of it); auto = "
                        "run.seed. The same seed gives the same schedule bit for bit."));
  for (const char* direction : {"command", "feedback"}) {
    const std::string prefix = std::string("link.") + direction + ".";
    const std::string what = std::string(direction) == "command" ? "master → slave" : "slave → master";
    for (const LinkKey& k : kLinkKeys) {
      schema.push_back(Auto(prefix + k.name, k.dimension, k.rule,
                            "link." + std::string(k.name) + " of the " + what + " direction; auto = link." + k.name +
                                "."));
    }
    schema.push_back(Text(prefix + "outages", "auto",
                          "link.outages of the " + what + " direction; auto = link.outages."));
  }
}

// The safety logic of docs/safety.md (teleop/link_watchdog.h, teleop/master_safety.h, teleop/slave_safety.h).
void AppendSafetyKeys(std::vector<KeySpec>& schema) {
  schema.push_back(Boolean("safety.enabled", false,
                           "Run the link watchdogs, the master's safety gate and the slave's safe hold "
                           "(docs/safety.md); off, the loop is exactly the one without them."));
  schema.push_back(Integer("safety.watchdog_periods", ValueRule::kPositive, "10",
                           "Missed periods of the peer's messages (1/loop.rate each) after which a watchdog declares "
                           "the link lost (10 at 1 kHz: 10 ms)."));
  schema.push_back(Quantity("safety.retract_distance", d::kLength, ValueRule::kPositive, "200 nm",
                            "How far the slave retracts z away from the sample when it loses the master; 200 nm releases the "
                            "reference tip (pull-off 25 nN on k_c = 0.2 N/m: 125 nm) from a press of up to 15 nN."));
  schema.push_back(Quantity("safety.retract_speed", d::kVelocity, ValueRule::kPositive, "1 um/s",
                            "Speed of the retraction ramp (force_curve.speed's default: the lever is not jerked)."));
  schema.push_back(Quantity("safety.rejoin_force", d::kForce, ValueRule::kPositive, "0.05 N",
                            "Commanded force at the handle below which a rejoin counts as quiet."));
  schema.push_back(Quantity("safety.rejoin_quiet_time", d::kTime, ValueRule::kNonNegative, "0.2 s",
                            "How long the commanded force must stay below safety.rejoin_force after a re-enable "
                            "before force returns."));
  schema.push_back(Text("safety.re_enable_at", "none",
                        "Times at which the scripted operator presses re-enable, comma-separated and ascending, e.g. "
                        "\"0.5 s, 2 s\"; none = never (a live session's operator presses it)."));
  schema.push_back(Text("safety.emergency_stop_at", "none",
                        "Times at which the scripted operator presses the emergency stop, comma-separated and "
                        "ascending; none = never. A live session (docs/live.md) records its operator's presses here "
                        "and in safety.re_enable_at, so replay repeats them."));
}

// The ROS 2 side of the DDS transport (teleop_dds/ros2_topics.h, docs/distributed.md "ROS 2"): a switch and one
// fully qualified ROS 2 topic name per stream; assembly/ros2_setup.h reads them.
void AppendRos2Keys(std::vector<KeySpec>& schema) {
  schema.push_back(Boolean("ros2.enabled", false,
                           "Also publish the tip and handle streams and take the device pose on ROS 2 topics "
                           "(geometry_msgs, ROS 2 wire rules), on the session's DDS domain and without a partition, "
                           "so ros2 topic echo and ROS 2 device drivers join without a bridge (sessions over DDS)."));
  struct Ros2Topic {
    const char* key;
    const char* default_value;
    const char* doc;
  };
  static const Ros2Topic kTopics[] = {
      {"tip_wrench_topic", "/nanoteleop/tip_wrench",
       "ROS 2 topic of the tip force f_T_S at tip scale (geometry_msgs/msg/WrenchStamped, frame slave_stage)."},
      {"handle_wrench_topic", "/nanoteleop/handle_wrench",
       "ROS 2 topic of the force the master actuators put on the handle, f_A_M, which a ROS 2 device driver renders "
       "(geometry_msgs/msg/WrenchStamped, frame master_base)."},
      {"tip_position_topic", "/nanoteleop/tip_position",
       "ROS 2 topic of the tip position p_ST (geometry_msgs/msg/PointStamped, frame slave_stage)."},
      {"tip_gap_topic", "/nanoteleop/tip_gap",
       "ROS 2 topic of the tip–sample gap d, as the point (0, 0, d) (geometry_msgs/msg/PointStamped, frame "
       "sample_surface)."},
      {"device_pose_topic", "/nanoteleop/device_pose",
       "ROS 2 topic the handle position p_MH is taken from (geometry_msgs/msg/PoseStamped; its orientation is "
       "ignored)."},
  };
  for (const Ros2Topic& t : kTopics) {
    schema.push_back(Text(std::string("ros2.") + t.key, t.default_value,
                          std::string(t.doc) + " A fully qualified name: a leading '/', letters, digits, '_' and "
                                               "'/' (the rules of docs/distributed.md \"ROS 2\"); all five distinct."));
  }
}

// The live devices of `nanoteleop session --device` (teleop/haptic_driver.h, docs/live.md "Devices"): the Linux
// input device (devices/evdev_driver.h) and a ROS 2 device driver (teleop_dds/ros2_device.h); assembly/device_setup.h
// reads them.
void AppendDeviceKeys(std::vector<KeySpec>& schema) {
  schema.push_back(Quantity("device.velocity_cutoff", d::kFrequency, ValueRule::kPositive, "50 Hz",
                            "Cutoff of the first-order low-pass on the handle velocity a live device estimates from "
                            "successive stamped positions (evdev in position mode, ros2)."));
  schema.push_back(Text("device.evdev.path", "/dev/input/event0",
                        "The Linux input event device of --device evdev (a 3-D mouse, a joystick); "
                        "/dev/input/by-id/ names stay the same across reboots."));
  schema.push_back(Choice("device.evdev.mode", {"position", "rate"},
                          "position = the axes' full travel spans the master workspace; rate = an axis deflection "
                          "is a hand velocity (device.evdev.speed at full deflection), integrated and clamped to "
                          "the workspace."));
  schema.push_back(Text("device.evdev.axes", "ABS_X ABS_Y ABS_Z",
                        "The EV_ABS axes that drive x, y and z of the handle: three names (ABS_X … ABS_RZ, "
                        "ABS_THROTTLE, ABS_WHEEL, ABS_HAT0X …) or codes 0–63, each once, '-' in front inverts one, "
                        "none leaves one still, e.g. \"ABS_X -ABS_Y ABS_Z\"."));
  schema.push_back(Text("device.evdev.buttons", "BTN_0 BTN_1",
                        "The EV_KEY codes of the primary (dead-man) and secondary (clutch) button: names (BTN_0 … "
                        "BTN_9, BTN_LEFT, BTN_TRIGGER, BTN_THUMB, BTN_SOUTH, …), codes 0–767 or none."));
  schema.push_back(Quantity("device.evdev.dead_band", d::kDimensionless, ValueRule::kUnitInterval, "0.05",
                            "Fraction of each axis's half range around its centre that reads as zero (the device's "
                            "own flat when larger); below 1."));
  schema.push_back(Quantity("device.evdev.speed", d::kVelocity, ValueRule::kPositive, "50 mm/s",
                            "Rate mode: hand speed at full deflection of an axis."));
  schema.push_back(Text("device.ros2.frame_id", "master_base",
                        "header.frame_id of the wrench the ros2 device publishes on ros2.handle_wrench_topic: the "
                        "base frame the ROS 2 driver expects (1 to 255 printable ASCII characters, no spaces)."));
  schema.push_back(Choice("device.ros2.force_sign", {"1", "-1"},
                          "1 = the wrench is the force on the user's hand (f_M); -1 = its reaction on the device, "
                          "for a driver that expects that sign."));
  schema.push_back(Quantity("device.ros2.timeout", d::kTime, ValueRule::kPositive, "0.1 s",
                            "Silence of the driver's pose stream (ros2.device_pose_topic) after which the ros2 "
                            "device counts as disconnected."));
}

std::vector<KeySpec> MakeSchema() {
  std::vector<KeySpec> schema = {
      // --- experiment, run and logging (nanoteleop run / sweep / replay, docs/run.md) ---
      Choice("experiment.kind",
             {"force_curve", "piezo_tracking", "teleoperation", "particle_pushing", "stability_map",
              "delay_robustness"},
             "What `nanoteleop run` does: force_curve = AFM force spectroscopy on the slave plant (force_curve.*, "
             "slave.*, cantilever.*, piezo.* keys); piezo_tracking = the z piezo stage tracking a triangle wave "
             "open-loop, inverse-compensated and closed-loop (piezo_tracking.* keys); teleoperation = the scaled "
             "bilateral loop of session/ on the reference teleoperated touch (docs/run.md); particle_pushing = the "
             "same loop pushing a particle along pushing.path with a virtual fixture (particle.*, pushing.* keys); "
             "stability_map = "
             "the teleoperated touch on a grid of controller × force scale × position scale, passive or not by the "
             "passivity observer, against the analytic bounds (stability_map.* keys); delay_robustness = the loop over "
             "an emulated link on a grid of one-way delay × loss × environment × passivity method, each cell "
             "bounded or unstable by its energy and oscillation (delay_robustness.* keys)."),
      Text("experiment.name", "unnamed", "A name for the run, copied into summary.json."),
      Integer("run.seed", ValueRule::kNonNegative, "1",
              "Seed of every random number generator of the run (same scenario + seed = byte-identical log.csv)."),
      Auto("run.duration", d::kTime, ValueRule::kPositive,
           "Simulated duration; auto = set by the experiment (force_curve: the approach and retract ramps, and "
           "force_curve refuses any other value; piezo_tracking: piezo_tracking.cycles periods; teleoperation: the "
           "operator script)."),
      Integer("logging.every", ValueRule::kPositive, "1",
              "Write every N-th tick (force_curve: every N-th sample) to log.csv."),
      Integer("logging.block_rows", ValueRule::kPositive, "1024",
              "Rows per flushed block of log.csv (a killed run leaves every complete block)."),
      // --- piezo tracking (experiment.kind = piezo_tracking; the z stage of actuators/piezo_stage.h) ---
      Quantity("piezo_tracking.offset", d::kLength, ValueRule::kNonNegative, "1 um",
               "Lowest point of the triangle-wave command (the z stage spans 0–10 um)."),
      Quantity("piezo_tracking.amplitude", d::kLength, ValueRule::kPositive, "8 um",
               "Peak-to-peak stroke of the triangle wave; offset + amplitude must stay within the 10 um range."),
      Quantity("piezo_tracking.frequency", d::kFrequency, ValueRule::kPositive, "1 Hz", "Triangle-wave frequency."),
      Integer("piezo_tracking.cycles", ValueRule::kPositive, "2",
              "Periods to run (when run.duration is auto); the summary is taken over the last complete period."),
      Quantity("piezo_tracking.time_step", d::kTime, ValueRule::kPositive, "100 us", "Stage tick dt."),
      // --- stability map (experiment.kind = stability_map; runner/stability_map.h) ---
      Text("stability_map.controllers", "force_reflecting,position_position,four_channel,virtual_coupling",
           "Comma-separated controller.architecture values mapped, in this order (each at most once)."),
      Quantity("stability_map.force_scale_min", d::kDimensionless, ValueRule::kPositive, "1e7",
               "Smallest force scale α_f of the map."),
      Quantity("stability_map.force_scale_max", d::kDimensionless, ValueRule::kPositive, "1e10",
               "Largest force scale α_f of the map (>= force_scale_min)."),
      Integer("stability_map.force_scale_count", ValueRule::kPositive, "7",
              "Number of log-spaced force scales from force_scale_min to force_scale_max (1 = the min only)."),
      Quantity("stability_map.position_scale_min", d::kDimensionless, ValueRule::kPositive, "1e-6",
               "Smallest z position scale α_p of the map (α_p lateral keeps the scenario's lateral/z ratio)."),
      Quantity("stability_map.position_scale_max", d::kDimensionless, ValueRule::kPositive, "1e-5",
               "Largest z position scale α_p of the map (>= position_scale_min)."),
      Integer("stability_map.position_scale_count", ValueRule::kPositive, "3",
              "Number of log-spaced position scales from position_scale_min to position_scale_max."),
      Quantity("stability_map.duration", d::kTime, ValueRule::kPositive, "3 s",
               "Simulated time per cell: the first part of the teleoperated touch (3 s = hold, approach, jump-in, "
               "press and hold, before the retraction)."),
      Quantity("stability_map.passivity_tolerance", d::kEnergy, ValueRule::kNonNegative, "1e-6 J",
               "ε of a cell's verdict: passive when the observed energy never falls below −ε (J at master scale)."),
      // --- delay robustness (experiment.kind = delay_robustness; runner/delay_robustness.h) ---
      Text("delay_robustness.delays", "0 ms, 25 ms, 50 ms, 100 ms, 200 ms, 400 ms",
           "Comma-separated one-way link delays of the map, ascending (each cell sets link.delay of both "
           "directions)."),
      Text("delay_robustness.loss_probabilities", "0, 0.05, 0.1, 0.2",
           "Comma-separated loss probabilities of the map, ascending, in [0, 1) (link.loss_probability of both "
           "directions)."),
      Quantity("delay_robustness.loss_burst_length", d::kDimensionless, ValueRule::kPositive, "5",
               "Mean burst of the Gilbert–Elliott losses of every cell (link.loss_burst_length; 1 = Bernoulli)."),
      Text("delay_robustness.environments", "free_space, hard_contact, jump_to_contact",
           "Comma-separated environments of the map: free_space (the hand moves, the tip far from the sample), "
           "hard_contact (a press on a stiff lever), jump_to_contact (the soft lever snaps in and is held)."),
      Text("delay_robustness.methods", "observer, one_port, two_port, wave_variables, local_model",
           "Comma-separated passivity.method values of the map: observer (no control), one_port (the passivity "
           "controller on the master), two_port (the two-port passivity approach on the delayed channel), "
           "wave_variables (scaled wave variables; controller.architecture = force_reflecting); local_model "
           "(controller.force_feedback = local_model with the observer only)."),
      Quantity("delay_robustness.duration", d::kTime, ValueRule::kPositive, "10 s",
               "Simulated time per cell: the environment's script (2.5 s) and the final hold, which carries the "
               "early and the late window (>= 2.5 s + 2·window)."),
      Quantity("delay_robustness.window", d::kTime, ValueRule::kPositive, "2 s",
               "Length of the early and the late window of the final hold in which the oscillation amplitudes are "
               "taken."),
      Quantity("delay_robustness.energy_tolerance", d::kEnergy, ValueRule::kNonNegative, "2e-3 J",
               "ε of a cell's energy verdict: bounded while the observed energy never falls below −ε (J, master "
               "scale)."),
      Quantity("delay_robustness.max_growth_ratio", d::kDimensionless, ValueRule::kPositive, "0.5",
               "Late-to-early amplitude ratio of the hand above which an oscillation beyond the amplitude floor "
               "counts as growing or sustained (unstable)."),
      Quantity("delay_robustness.amplitude_floor", d::kLength, ValueRule::kPositive, "0.5 mm",
               "Hand oscillation amplitude (half peak-to-peak) below which a cell's late window counts as at rest."),
      Quantity("delay_robustness.hard_contact_stiffness", d::kStiffness, ValueRule::kPositive, "5 N/m",
               "Lever stiffness k_c of the hard_contact environment (felt as α_f·α_p·k_e)."),
      Quantity("delay_robustness.free_space_clearance", d::kLength, ValueRule::kPositive, "500 nm",
               "Height of the tip above the sample at the start of the free_space environment."),
      // --- master and slave in two processes over DDS (nanoteleop master | slave, run --transport dds;
      //     distributed/, docs/distributed.md) ---
      Integer("dds.domain_id", ValueRule::kNonNegative, "0",
              "DDS domain of the master and slave processes, 0–232 (ROS_DOMAIN_ID semantics); processes on other "
              "domains never see each other."),
      Text("dds.partition", "nanoteleop",
           "DDS partition of every session topic: two sessions on one domain with different partitions exchange "
           "nothing (letters, digits and . _ - / only)."),
      Quantity("dds.discovery_timeout", d::kTime, ValueRule::kPositive, "10 s",
               "How long master and slave wait to find each other (and exchange the scenario) before giving up."),
      Quantity("dds.lockstep_timeout", d::kTime, ValueRule::kPositive, "5 s",
               "Lock-step clock: how long one side waits for the other's frame of a tick before it declares the "
               "link lost (wall time; a tick of the dynamic slave can take milliseconds)."),
      // --- tip ---
      Quantity("tip.radius", d::kLength, ValueRule::kPositive, "20 nm", "Tip apex radius R."),
      Text("tip.material", "silicon",
           "Tip material from the material table (docs/materials.md); sets Hamaker constant, modulus, Poisson "
           "ratio and water contact angle unless those keys are given."),
      Auto("tip.youngs_modulus", d::kPressure, ValueRule::kPositive,
           "Tip Young's modulus E; auto = from tip.material."),
      Auto("tip.poisson_ratio", d::kDimensionless, ValueRule::kPoissonRatio,
           "Tip Poisson ratio; auto = from tip.material."),
      Quantity("tip.cone_half_angle", d::kAngle, ValueRule::kOpenRightAngle, "20 deg",
               "Half-angle of a conical tip (used by interaction.van_der_waals.model = cone_plane)."),
      Quantity("tip.cylinder_length", d::kLength, ValueRule::kPositive, "100 nm",
               "Length of a cylindrical probe lying parallel to the sample (model = cylinder_plane)."),
      // --- sample ---
      Text("sample.material", "silicon_dioxide", "Sample material from the material table (docs/materials.md)."),
      Auto("sample.youngs_modulus", d::kPressure, ValueRule::kPositive,
           "Sample Young's modulus E; auto = from sample.material."),
      Auto("sample.poisson_ratio", d::kDimensionless, ValueRule::kPoissonRatio,
           "Sample Poisson ratio; auto = from sample.material."),
      Auto("sample.radius", d::kLength, ValueRule::kPositive,
           "Radius of a spherical sample (a particle); auto = a flat sample. Required by model = sphere_sphere."),
      // --- particle pushing (experiment.kind = particle_pushing; contact/particle_pushing.h, docs/models.md §4) ---
      Quantity("particle.radius", d::kLength, ValueRule::kPositive, "14 nm", "Radius R_p of the pushed particle."),
      Text("particle.material", "gold",
           "Particle material from the material table (Hamaker constant, modulus, density, water contact angle)."),
      Text("pushing.path", "0 nm 0 nm; 60 nm 0 nm; 60 nm 40 nm",
           "Particle path in the sample plane: vertices \"x y\" separated by ';' (2 to 8, consecutive ones distinct); "
           "the particle starts at the first."),
      Quantity("pushing.tip_height", d::kLength, ValueRule::kNonNegative, "3 nm",
               "Tip apex height above the substrate while pushing; with the radii it sets the tip–particle contact "
               "angle (must be < 2·particle.radius)."),
      Choice("pushing.contact_law", {"jkr", "dmt"},
             "Contact radius law of the tip–particle and particle–substrate contacts (adhesion from the pairs' "
             "Hamaker constants)."),
      Quantity("pushing.tip_particle_shear_strength", d::kPressure, ValueRule::kPositive, "100 MPa",
               "Interfacial shear strength τ of the tip–particle contact (Bowden–Tabor τ·π·a²)."),
      Quantity("pushing.particle_substrate_shear_strength", d::kPressure, ValueRule::kPositive, "100 MPa",
               "Interfacial shear strength τ of the particle–substrate contact."),
      Quantity("pushing.tip_vertical_load", d::kForce, ValueRule::kNonNegative, "0 N",
               "Vertical load of the tip pressing the particle down while pushing."),
      Quantity("pushing.lateral_stiffness", d::kStiffness, ValueRule::kPositive, "2 N/m",
               "Lateral stiffness of the tip–particle coupling (cantilever torsion in series with the contact); "
               "felt as α_f·α_p·k while the push builds up."),
      Quantity("pushing.speed", d::kVelocity, ValueRule::kPositive, "20 nm/s",
               "Tip speed of the operator's pushing strokes (slave scale)."),
      Quantity("pushing.operator_deviation", d::kLength, ValueRule::kNonNegative, "4 nm",
               "Sideways miss of the operator's intention at the middle of each stroke (slave scale)."),
      Quantity("pushing.approach_margin", d::kLength, ValueRule::kPositive, "4 nm",
               "Clearance between tip and particle when the tip moves behind the particle for the next stroke."),
      Boolean("pushing.fixture", true, "Render a path-guidance virtual fixture along the tip's planned path."),
      Quantity("pushing.fixture_stiffness", d::kStiffness, ValueRule::kNonNegative, "0.5 N/m",
               "Fixture stiffness K at the tip scale (felt as α_f·α_p·K)."),
      Quantity("pushing.fixture_damping", d::kDamping, ValueRule::kNonNegative, "1e-3 N*s/m",
               "Fixture damping B across the path at the tip scale (felt as α_f·α_p·B)."),
      // --- cantilever ---
      Auto("cantilever.stiffness", d::kStiffness, ValueRule::kPositive,
           "Normal spring constant k_c; auto = 0.2 N/m, or from the beam geometry when cantilever.length is given."),
      Auto("cantilever.resonance_frequency", d::kFrequency, ValueRule::kPositive,
           "First flexural resonance f0; auto = 13 kHz, or from the beam geometry when cantilever.length is given."),
      Quantity("cantilever.quality_factor", d::kDimensionless, ValueRule::kPositive, "50",
               "Quality factor Q of the first mode (≈ 50 in air, 1–5 in liquid, ≥ 1000 in vacuum)."),
      Auto("cantilever.length", d::kLength, ValueRule::kPositive,
           "Beam length L; with width and thickness it gives k_c and f0 (docs/models.md §7); auto = not given."),
      Auto("cantilever.width", d::kLength, ValueRule::kPositive, "Beam width w (with cantilever.length)."),
      Auto("cantilever.thickness", d::kLength, ValueRule::kPositive, "Beam thickness t (with cantilever.length)."),
      Text("cantilever.material", "silicon", "Beam material (Young's modulus, density) for the geometry form."),
      Quantity("cantilever.tip_height", d::kLength, ValueRule::kPositive, "15 um",
               "Tip height, for the lateral (torsional) spring constant."),
      // --- environment ---
      Quantity("environment.temperature", d::kTemperature, ValueRule::kPositive, "298.15 K",
               "Temperature T (sets the Kelvin radius and thermal noise)."),
      Quantity("environment.relative_humidity", d::kDimensionless, ValueRule::kOpenUnitInterval, "40 %",
               "Relative humidity p/p0 of water vapour."),
      // --- van der Waals ---
      Auto("interaction.van_der_waals.hamaker_constant", d::kEnergy, ValueRule::kAny,
           "Hamaker constant A of the tip–sample pair across air; auto = geometric mean of the materials' "
           "constants (sqrt(A_tip·A_sample))."),
      Choice("interaction.van_der_waals.model",
             {"sphere_plane", "sphere_plane_exact", "sphere_sphere", "cylinder_plane", "cone_plane"},
             "Geometry of the van der Waals law: Derjaguin sphere–plane −AR/(6d²), exact Hamaker sphere–plane, "
             "sphere–sphere, cylinder parallel to a plane, cone apex–plane."),
      Boolean("interaction.van_der_waals.retarded", false,
              "Apply Gregory's retardation factor 1/(1 + 14d/λ) (sphere–plane only)."),
      Quantity("interaction.van_der_waals.retardation_wavelength", d::kLength, ValueRule::kPositive, "100 nm",
               "Characteristic wavelength λ of the retardation factor."),
      // --- capillary ---
      Boolean("interaction.capillary.enabled", true, "Include the water meniscus (capillary) force."),
      Auto("interaction.capillary.contact_angle", d::kAngle, ValueRule::kAcuteAngle,
           "Water contact angle θ used on both tip and sample; auto = each material's own angle."),
      Quantity("interaction.capillary.surface_tension", d::kStiffness, ValueRule::kPositive, "0.072 N/m",
               "Liquid–vapour surface tension γ of water."),
      Quantity("interaction.capillary.molar_volume", d::kMolarVolume, ValueRule::kPositive, "18e-6 m^3/mol",
               "Molar volume V_m of the liquid (Kelvin radius)."),
      Auto("interaction.capillary.rupture_distance", d::kLength, ValueRule::kPositive,
           "Gap at which the neck ruptures on retraction; auto = max(13.8·a0, neck formation gap)."),
      Choice("interaction.capillary.distance_law", {"linear", "circular_meniscus"},
             "How the meniscus force decays with the gap: linear to zero at rupture (pyDAMPF) or the "
             "circular-meniscus (Laplace–Kelvin) law."),
      Auto("interaction.capillary.asperity_radius", d::kLength, ValueRule::kPositive,
           "Radius r of one hemispherical asperity on the tip apex (rough-tip meniscus: pull-off rises with RH "
           "from 2πrγΣ towards 2πRγΣ, docs/models.md); auto = smooth sphere, no asperity."),
      Quantity("interaction.capillary.asperity_height", d::kLength, ValueRule::kNonNegative, "0 nm",
               "Height h by which the asperity apex protrudes beyond the sphere (with asperity_radius; must "
               "stay 0 without it)."),
      // --- electrostatic ---
      Boolean("interaction.electrostatic.enabled", false, "Include the tip–sample electrostatic force."),
      Quantity("interaction.electrostatic.bias", d::kVoltage, ValueRule::kAny, "0 V", "Tip–sample bias voltage."),
      Quantity("interaction.electrostatic.contact_potential", d::kVoltage, ValueRule::kAny, "0 V",
               "Contact potential difference V_CPD; the force depends on (bias − contact_potential)²."),
      Choice("interaction.electrostatic.model", {"sphere_plane", "sphere_plane_hudlet", "sphere_plane_exact"},
             "Conducting sphere–plane: −πε0εr·R·V²/d (d ≪ R limit; a run that evaluates it beyond d = R/5 is "
             "warned once), Hudlet's −πε0εr·R²V²/(d(d+R)), or the exact image-charge series "
             "F = 2πε0εr·V²·Σ(coth α − n·coth nα)/sinh nα, cosh α = 1 + d/R (any d/R)."),
      Quantity("interaction.electrostatic.relative_permittivity", d::kDimensionless, ValueRule::kPositive, "1",
               "Relative permittivity εr of the gap medium."),
      // --- contact ---
      Choice("interaction.contact.model", {"dmt", "hertz", "jkr", "maugis_dugdale"},
             "Contact mechanics law in contact (gap < a0)."),
      Quantity("interaction.contact.intermolecular_distance", d::kLength, ValueRule::kPositive, "0.165 nm",
               "Intermolecular (contact) distance a0: contact begins at gap = a0; van der Waals saturates there."),
      Quantity("interaction.contact.equilibrium_separation", d::kLength, ValueRule::kPositive, "0.3 nm",
               "Equilibrium separation z0 of the surface potential, for the Tabor/Maugis parameter and the "
               "Maugis–Dugdale law."),
      Auto("interaction.contact.reduced_modulus", d::kPressure, ValueRule::kPositive,
           "Reduced modulus E*; auto = from tip and sample Young's moduli and Poisson ratios."),
      Auto("interaction.contact.work_of_adhesion", d::kStiffness, ValueRule::kPositive,
           "Work of adhesion W; auto = A/(12π·a0²), consistent with the Hamaker constant."),
      Quantity("interaction.contact.viscosity", d::kViscosity, ValueRule::kNonNegative, "1e5 Pa*s",
               "Kelvin–Voigt contact viscosity η: damping force −η·√(R(a0 − d))·ḋ in contact (gap d < a0), "
               "felt by the dynamic slave only; the default damps the contact mode of the reference lever "
               "critically (docs/models.md); 0 = no contact dissipation (the tip bounces after jump-in)."),
      // --- slave plant ---
      Choice("slave.model", {"quasi_static", "dynamic"},
             "Slave model: quasi-static equilibrium with jump detection, or the cantilever ODE integrated with "
             "CVODE."),
      Quantity("slave.force_control.damping", d::kDamping, ValueRule::kPositive, "1e-3 N*s/m",
               "Damping b_s of the force-driven stage m_s·v̇ + b_s·v = sat(F_sa) + k_c·δ (session/slave_side.h "
               "step 2b), realised when controller.architecture commands the slave's force (position_position, "
               "four_channel, virtual_coupling)."),
      Quantity("slave.force_control.bandwidth", d::kFrequency, ValueRule::kPositive, "1 kHz",
               "Mechanical corner f_s = b_s/(2π·m_s) of the force-driven stage (sets m_s)."),
      Quantity("slave.force_control.max_force", d::kForce, ValueRule::kPositive, "1 uN",
               "Per-axis limit of the actuator force F_sa the force-driven stage realises (the command is "
               "clamped)."),
      Boolean("piezo.z.ideal", false, "Treat the z piezo as an ideal position source (no stage dynamics)."),
      Quantity("piezo.z.natural_frequency", d::kFrequency, ValueRule::kPositive, "2 kHz",
               "Closed-loop bandwidth f_n of the z stage (second order)."),
      Quantity("piezo.z.damping_ratio", d::kDimensionless, ValueRule::kPositive, "0.7",
               "Damping ratio ζ of the z stage."),
      // The z axis of the piezo stage of experiment.kind = piezo_tracking (actuators/piezo_stage.h); defaults =
      // actuators::MakeDefaultZAxisParams(). `identify piezo-bouc-wen` / `piezo-creep` print these keys.
      Quantity("piezo.z.piezo_coefficient", d::kLength / d::kVoltage, ValueRule::kPositive, "0.1 um/V",
               "Bouc–Wen piezo coefficient d_p of the piezo_tracking z stage, x = d_p·u − h (the slave plant's "
               "simplified stage ignores it)."),
      Quantity("piezo.z.bouc_wen_a", d::kDimensionless, ValueRule::kNonNegative, "0.3",
               "Bouc–Wen A of the piezo_tracking z stage, ḣ = A·d_p·u̇ − B·abs(u̇)·h − Γ·u̇·abs(h)."),
      Quantity("piezo.z.bouc_wen_b", d::kVoltage.Inverse(), ValueRule::kAny, "0.02 1/V",
               "Bouc–Wen B of the piezo_tracking z stage; B must be >= abs(Γ) (bounded, dissipative loops)."),
      Quantity("piezo.z.bouc_wen_gamma", d::kVoltage.Inverse(), ValueRule::kAny, "0.01 1/V",
               "Bouc–Wen Γ of the piezo_tracking z stage."),
      Quantity("piezo.z.creep_factor", d::kDimensionless, ValueRule::kNonNegative, "0.015",
               "Log creep γ of the piezo_tracking z stage, 1 + γ·log10(t/t0) per decade, in [0, 0.1]; 0 disables "
               "creep."),
      Quantity("piezo.z.creep_reference_time", d::kTime, ValueRule::kPositive, "0.1 s",
               "Reference time t0 of the log creep law of the piezo_tracking z stage (< 1000 s, the end of the "
               "stage's Kelvin–Voigt fit window)."),
      // --- master device ---
      Quantity("master.mass", d::kMass, ValueRule::kPositive, "0.1 kg", "Moving mass m_m of the haptic device."),
      Quantity("master.damping", d::kDamping, ValueRule::kNonNegative, "0.5 N*s/m",
               "Physical viscous damping b_m of the device (what passivity of a sampled wall is paid with)."),
      Quantity("master.max_force", d::kForce, ValueRule::kPositive, "3 N", "Peak force the device can render."),
      Quantity("master.continuous_force", d::kForce, ValueRule::kPositive, "0.9 N",
               "Continuous force rating of the device (<= master.max_force): as the motors warm (first-order I²t "
               "load, master.thermal_time_constant) the force clamp falls from master.max_force to this, like a "
               "vendor driver's warm-motor protection (docs/models.md §9.2)."),
      Quantity("master.thermal_time_constant", d::kTime, ValueRule::kPositive, "30 s",
               "Thermal time constant τ_th of the device's motor windings: a force held at F gives the load "
               "(F/master.continuous_force)²·(1 − e^(−t/τ_th)); the clamp starts to fall at 0.7."),
      Quantity("master.coulomb_friction", d::kForce, ValueRule::kNonNegative, "0.05 N",
               "Coulomb friction f_c of the device (with the encoder resolution it bounds passive stiffness, Abbott–Okamura)."),
      Quantity("master.encoder_resolution", d::kLength, ValueRule::kPositive, "0.055 mm",
               "Position resolution of the device's encoders (Phantom Omni class)."),
      Choice("master.control_mode", {"open_loop_impedance", "closed_loop_impedance", "closed_loop_admittance"},
             "How the device renders force (docs/models.md §10.1); sets its Z-width."),
      Quantity("master.force_gain", d::kDimensionless, ValueRule::kNonNegative, "2",
               "Force-feedback gain K_F of closed-loop impedance control (handle force sensor)."),
      Quantity("master.admittance.virtual_mass", d::kMass, ValueRule::kPositive, "0.5 kg",
               "Virtual mass M_v of closed-loop admittance control (docs/models.md §10.1)."),
      Quantity("master.admittance.virtual_damping", d::kDamping, ValueRule::kNonNegative, "5 N*s/m",
               "Virtual damping B_v of closed-loop admittance control."),
      Quantity("master.admittance.inner_stiffness", d::kStiffness, ValueRule::kNonNegative, "5000 N/m",
               "Stiffness K_p of the inner position loop of closed-loop admittance control."),
      Quantity("master.admittance.inner_damping", d::kDamping, ValueRule::kNonNegative, "2 N*s/m",
               "Damping K_d of the inner position loop of closed-loop admittance control."),
      // --- operator ---
      Quantity("operator.mass", d::kMass, ValueRule::kPositive, "0.1 kg", "Hand/arm mass m_h in contact with the device."),
      Quantity("operator.damping", d::kDamping, ValueRule::kNonNegative, "2 N*s/m", "Hand damping b_h."),
      Quantity("operator.stiffness", d::kStiffness, ValueRule::kNonNegative, "300 N/m", "Hand stiffness k_h (grasp)."),
      // --- the operator's touch script (experiment.kind = teleoperation, stability_map; session/touch_scenario.h) ---
      FilePath("operator.input", "model",
               "What drives the handle in a teleoperation run: model = the operator model following the touch script "
               "(operator.touch.*); else a CSV file of the hand force (it drives the handle) or of the hand position "
               "(the operator model's intention) (docs/operator_input.md), relative to the scenario file."),
      Quantity("operator.touch.press_force", d::kForce, ValueRule::kPositive, "0.2 N",
               "Felt force at the hand the operator presses to after the approach (the press target follows the felt "
               "stiffness α_f·α_p·k_c)."),
      Quantity("operator.touch.press_hold", d::kTime, ValueRule::kPositive, "0.5 s",
               "Hold at the press force before the retraction."),
      Quantity("operator.touch.lateral_offset", d::kLength, ValueRule::kAny, "3 mm",
               "Handle x travel of the approach (3 mm at α_p lateral 1e-5 is 30 nm at the tip: exercises the XY "
               "stage)."),
      Integer("operator.touch.retract_strokes", ValueRule::kNonNegative, "3",
              "Clutch-indexed retraction strokes after the first retraction (clutch open: the handle goes back down "
              "to -30 mm; closed: up to +30 mm)."),
      Quantity("operator.touch.stroke_duration", d::kTime, ValueRule::kPositive, "2.5 s",
               "Duration of each stroke's retraction from -30 mm to +30 mm at the hand."),
      // --- scaling and controller ---
      Quantity("scaling.position", d::kDimensionless, ValueRule::kPositive, "1e-6",
               "Position scale α_p along z: slave metres per master metre (1e-6: 1 mm at the hand is 1 nm at the tip)."),
      Quantity("scaling.position_lateral", d::kDimensionless, ValueRule::kPositive, "1e-5",
               "Position scale α_p along x and y."),
      Quantity("scaling.force", d::kDimensionless, ValueRule::kPositive, "1e8",
               "Force scale α_f: master newtons per tip newton (1e8: 1 nN at the tip is 0.1 N at the hand)."),
      Text("scaling.clutch_toggle_at", "none",
           "Times at which the operator toggles the clutch (indexing), comma-separated and ascending, e.g. \"1 s, "
           "1.5 s\": the first opens it (the hand moves without moving the tip), the next closes it (the map "
           "re-anchors, the tip goes on from where it stopped), and so on; an odd count leaves it open. none = the "
           "touch script's strokes (operator.touch.retract_strokes); a list replaces them. A live session "
           "(docs/live.md) records its operator's clutch key here, so replay repeats it."),
      Choice("controller.architecture", {"force_reflecting", "position_position", "four_channel", "virtual_coupling"},
             "Scaled bilateral controller (docs/models.md §9.3)."),
      Quantity("controller.virtual_damping", d::kDamping, ValueRule::kNonNegative, "0.2 N*s/m",
               "Virtual damping b_v added on the master by the force-reflecting servo."),
      Quantity("controller.force_filter_cutoff", d::kFrequency, ValueRule::kPositive, "200 Hz",
               "Cutoff of the first-order filter H_f on the reflected force."),
      Quantity("controller.coupling_stiffness", d::kStiffness, ValueRule::kPositive, "300 N/m",
               "Virtual-coupling spring K_vc (controller.architecture = virtual_coupling)."),
      Quantity("controller.coupling_damping", d::kDamping, ValueRule::kNonNegative, "2 N*s/m",
               "Virtual-coupling damper B_vc."),
      Quantity("controller.master_pd_stiffness", d::kStiffness, ValueRule::kPositive, "100 N/m",
               "Master position controller C_m stiffness (position_position, four_channel)."),
      Quantity("controller.master_pd_damping", d::kDamping, ValueRule::kNonNegative, "5 N*s/m",
               "Master position controller C_m damping."),
      Choice("controller.force_feedback", {"measured", "local_model"},
             "What the controller reads as the tip force: measured = the force the slave sends, as the link delivers "
             "it; local_model = the slave's local linear force model f_0 + G·(p − p_0), fitted from its sensed force "
             "and stage position and sent at controller.local_model.rate, evaluated by the master every tick at the "
             "position it commands (docs/models.md §10.7; not with position_position, which reads no force)."),
      Auto("controller.local_model.rate", d::kFrequency, ValueRule::kPositive,
           "Rate at which the slave publishes its local force model (controller.force_feedback = local_model); "
           "auto = loop.rate; must be <= loop.rate and divide it (loop.rate/rate an integer)."),
      Quantity("controller.local_model.time_constant", d::kTime, ValueRule::kPositive, "20 ms",
               "Time constant τ of the exponential forgetting of the local model's least-squares fit (samples of "
               "age t weigh exp(−t/τ))."),
      Quantity("controller.local_model.min_position_spread", d::kLength, ValueRule::kPositive, "0.01 nm",
               "Weighted spread of the stage position below which the local model holds its gradient and anchors "
               "at the newest sample (the stage does not move)."),
      Choice("controller.acceleration_estimate", {"observer", "differentiator"},
             "Acceleration/force estimate of the four_channel law (teleop/controller.h (c)): observer = the slave "
             "stage's disturbance observer removes the external force (local force feedback, no acceleration "
             "differentiated); differentiator = the model masses on backward-difference accelerations (100 Hz "
             "low-pass)."),
      Quantity("controller.observer_bandwidth", d::kFrequency, ValueRule::kPositive, "200 Hz",
               "Bandwidth f_o of the slave's disturbance observer Q = ω_o/(s + ω_o) (four_channel with "
               "controller.acceleration_estimate = observer; below the slave's sub-step rate)."),
      // --- passivity on the delayed, lossy channel (docs/models.md §10.6) ---
      Choice("passivity.method", {"observer", "one_port", "two_port", "wave_variables"},
             "Passivity layer of the loop: observer = the one-port passivity observer only (the force untouched); "
             "one_port = its Hannaford–Ryu controller on the received slave values; two_port = the two-port "
             "time-domain passivity approach on the delayed channel (each side sends its input energy); "
             "wave_variables = scaled wave variables (controller.architecture = force_reflecting only)."),
      Quantity("passivity.max_damping", d::kDamping, ValueRule::kPositive, "50 N*s/m",
               "Largest damping a passivity controller adds on the master per axis (one_port, two_port; master "
               "scale)."),
      Quantity("passivity.min_velocity", d::kVelocity, ValueRule::kPositive, "1e-6 m/s",
               "Master speed below which a passivity controller adds no damping (one_port, two_port)."),
      Quantity("passivity.wave_impedance", d::kDamping, ValueRule::kPositive, "1 N*s/m",
               "Wave impedance b of wave_variables at master scale: its series stiffness b/T equals the felt "
               "contact stiffness α_f·α_p·k_c = 20 N/m of the reference touch at T = 50 ms one way, and its "
               "apparent inertia b·T = 0.05 kg stays below the hand and device mass."),
      Quantity("loop.rate", d::kFrequency, ValueRule::kPositive, "1 kHz", "Haptic control loop rate 1/T."),
      Quantity("analysis.band_min", d::kFrequency, ValueRule::kPositive, "0.1 Hz",
               "Lowest frequency of the transparency and Llewellyn analysis."),
      Quantity("analysis.band_max", d::kFrequency, ValueRule::kPositive, "30 Hz",
               "Highest frequency of the transparency analysis (the human motor band reaches ~10 Hz)."),
      Quantity("analysis.contact_load", d::kForce, ValueRule::kAny, "2 nN",
               "Load on the tip–sample contact at the operating point where analyze and stability_map take the "
               "contact stiffness k_n = dF/dδ of interaction.contact.model (Hertz/DMT 2E*a, JKR/Maugis–Dugdale the "
               "slope of their load–indentation curve); must be above the model's pull-off force (hertz: > 0)."),
      // --- force curve ---
      Quantity("force_curve.start", d::kLength, ValueRule::kAny, "200 nm",
               "Piezo height above the surface where the approach starts (0 = undeflected tip touching)."),
      Quantity("force_curve.end", d::kLength, ValueRule::kAny, "-10 nm",
               "Lowest piezo position of the approach (negative = pressed into the sample)."),
      Auto("force_curve.trigger_force", d::kForce, ValueRule::kPositive,
           "Stop the approach early when the cantilever force k_c·δ reaches this load; auto = no trigger."),
      Auto("force_curve.retract_end", d::kLength, ValueRule::kAny,
           "Highest piezo position of the retraction; auto = force_curve.start (a soft lever may need more to "
           "release)."),
      Quantity("force_curve.speed", d::kVelocity, ValueRule::kPositive, "1 um/s", "Piezo speed of both ramps."),
      Auto("force_curve.output_interval", d::kTime, ValueRule::kPositive,
           "Time between logged samples; auto = the time for 0.05 nm of piezo travel."),
  };
  AppendLinkKeys(schema);
  AppendSafetyKeys(schema);
  AppendRos2Keys(schema);
  AppendDeviceKeys(schema);
  return schema;
}

}  // namespace

const std::vector<KeySpec>& ScenarioSchema() {
  static const std::vector<KeySpec> schema = MakeSchema();
  return schema;
}

}  // namespace nanoteleop::config
