#pragma once
/// The in-process closed loop of scaled bilateral teleoperation, three-dimensional (issue 4 item 8):
///
///   IntentionScript → HumanOperator → master device (HapticDevice3 | PhantomDevice) ─┐
///        ▲ f_A_M                                                                      │ measured p_MH, v_MH
///        └── passivity observer/controller ◄── bilateral controller ◄── ScalingMap ◄──┘
///                                                  │ MasterCommand          ▲ SlaveFeedback
///                                   ═══════ teleop transport seam (InProcessLink, delay/loss) ═══════
///                                                  ▼                        │
///            slave servo (stage X, Y: ideal | 2nd order; Z: SlaveModel) → cantilever → force sensor
///
/// Two objects, one per side of the seam, each with a `Tick()`; they exchange ONLY `MasterCommand` and
/// `SlaveFeedback` (sequence number + timestamp) through `MasterSideTransport` / `SlaveSideTransport`, so a DDS
/// transport between two processes can replace the InProcessLink without touching controllers or the plant.
/// `Session` owns both sides and the link and steps them at the loop rate: master tick n, then slave tick n.
/// With zero transport delay the command of master tick n is used by slave tick n, and the feedback of slave
/// tick n by master tick n + 1 (one tick of round-trip latency is inherent in the sampled loop).
///
/// Master tick n (time t_n = n·T, T = 1/loop_rate):
///   1. newest SlaveFeedback, if one arrived (else the previous one is reused; stale_ticks counts);
///   2. intention x_intent(t_n); operator force F_h from the hand = handle state at the start of the tick. With
///      `lump_arm_mass` the arm mass m_a is added to the device mass and `force_without_inertia` is applied
///      (teleop/human_operator.h), so the coupled hand–device mass is integrated exactly;
///   3. measurement (quantised p_MH, filtered v_MH, optional handle force sensor F_h);
///   4. ScalingMap: p_ST,c = clamp_S(o_S + α_p∘clamp_M(p_MH)) with the clutch schedule (indexing), and the force
///      shaping f = shape(α_f∘f_T_S) (compression + saturation, scaling/force_shaping.h);
///   5. controller (any of the four laws) on the measurement in *controller coordinates*:
///      p̃_MH = p_MH + (o_S − o_0)⊘α_p (o_0 = the anchor offset the controller was built with; the shift follows the
///      clutch re-anchoring, so every law sees a consistent master–slave map) and on the feedback whose f_T_S is
///      replaced by the shaped force f⊘α_f. The slave reference it returns is replaced by the ScalingMap command
///      (clamped, held while the clutch is open). While the clutch is open f_A_M = 0 (force feedback disengaged);
///   6. scaled passivity observer (always) and controller (optional) on (f_A_M, v_MH, raw received f_T_S, v_ST);
///   7. device step with F_h and f_A_M (the device saturates it: 3 N peak by default);
///   8. MasterCommand {sequence n, timestamp t_n, p_MH, v_MH, p_ST_command, …} sent.
/// Slave tick n (from t_n to t_n + T, `slave_substeps` sub-steps of T/N):
///   1. newest MasterCommand, if one arrived (else the stage holds the last reference);
///   2. servo: the stage reference is p_ST_command, clamped to the slave workspace. The AFM stage is a position
///      source (docs/models.md §9.3(b)): the force commands f_S_command of the force-driven laws (position–position,
///      four-channel) are carried on the wire but not realised — all four laws drive the stage through
///      p_ST_command;
///   3. X, Y: ideal (p = reference at the end of the tick) or second-order closed-loop stage G(s) (exact ZOH per
///      sub-step, actuators/piezo_dynamics.h; default §12: 500 Hz, ζ = 0.7). Z: the SlaveModel — quasi-static
///      (ideal piezo, equilibrium with jumps) or dynamic (CVODE across each sub-step, 2 kHz second-order piezo inside
///      the plant); the Z command ramps linearly from the previous reference over the tick. Lateral motion over the
///      flat sample does NOT change the gap (no topography yet; the lateral tip force is 0 unless the particle plant
///      below is on);
///   4. read-out: normal force k·δ_r and lateral (torsion) force through the cantilever sensor model (optical lever
///      + optional detector noise + 16-bit ADC, actuators/cantilever_sensor.h) — or the ideal k_c·δ with
///      `use_force_sensor = false`;
///   5. SlaveFeedback {sequence n, timestamp t_n + T, p_ST (stage), v_ST, f_T_S = (0, F_lat, F_n)} sent.
///      f_T_S.x (along the beam axis) is not sensed by an optical lever and is 0; f_T_S.y is the torsion channel
///      (with the particle plant on: f_T_S.x/y = the push reaction, sent ideally).
///
/// Frames and signs (docs/conventions.md, scaling/workspace_box.h): M master base, H handle, S stage (origin at the
/// centre of travel), T tip; z away from the sample on both sides. The sample surface is the plane
/// z = `surface_z_S` in S, so the piezo position of the slave model is Z = p_ST.z − surface_z_S, the gap d and
/// deflection δ are those of simulation/slave_model.h, and f_T_S.z > 0 is repulsive.
///
/// Optional particle pushing (default off; issue 5 item 5.5): with `slave.particle.enabled` the slave side carries a
/// lateral particle plant (contact/particle_pushing.h): per sub-step, with the tip axis at the stage's (x, y) and the
/// apex at the current gap d above the sample, the particle on the sample plane is pushed quasi-statically (it moves
/// so the push never exceeds the critical force of the active mode: sliding, rolling; sticking = the tip slips over
/// it and it stays). The reaction −F·e is the lateral tip force f_T_S.x/y, sent ideally (not through the optical
/// lever) in the feedback, so the controller reflects it to the hand. With `master.path_fixture_enabled` the master
/// side renders a PathGuidanceFixture (teleop/virtual_fixture.h; polyline in S) at the commanded tip
/// p_S = α_p∘p_MH + o_S (measured p_MH, v_MH) while the clutch is engaged, f_A_M += α_f∘f_S, added after the
/// passivity controller (the observer watches the bilateral channel only; the fixture is a passive spring–damper).
/// Both off leave every computation of the session unchanged.
/// Real time: everything is allocated and validated at construction (common::ValidationError); `Tick()`/`Step()`
/// are noexcept, never allocate and never throw (the dynamic slave's CVODE workspace is allocated at construction).
/// Failures are status codes: a slave failure sets kSlaveFault in the feedback (controllers then stop), the
/// failure message is kept in the SlaveSide.
/// Determinism: one seed; every noise source gets a substream RandomGenerator(seed).Split(StreamId(name)):
/// "transport.command", "transport.feedback" (loss patterns), "sensor" (detector noise; its own
/// "sensor.normal_detector"/"sensor.lateral_detector" below that). Same seed → bit-identical sample streams.
/// Units: SI everywhere (m, m/s, N, J, s).

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "actuators/cantilever_sensor.h"
#include "actuators/piezo_dynamics.h"
#include "contact/particle_pushing.h"
#include "scaling/scaling_map.h"
#include "simulation/slave_model.h"
#include "teleop/controller.h"
#include "teleop/haptic_device.h"
#include "teleop/human_operator.h"
#include "teleop/intention.h"
#include "teleop/passivity.h"
#include "teleop/phantom_device.h"
#include "teleop/transport.h"
#include "teleop/virtual_fixture.h"

namespace nanoteleop::session {

enum class MasterDeviceKind { kCartesian, kPhantom };
enum class LateralStageModel { kIdeal, kSecondOrder };

/// A time interval [open_s, close_s) during which the clutch is open (indexing: the slave holds).
struct ClutchInterval {
  double open_s = 0.0;   ///< s
  double close_s = 0.0;  ///< s, > open_s
};

struct MasterSideParams {
  MasterDeviceKind device_kind = MasterDeviceKind::kCartesian;
  teleop::HapticDevice3Params device{};   ///< kCartesian (m, b, F_c, F_max, encoder, workspace = end stops)
  teleop::PhantomDeviceParams phantom{};  ///< kPhantom
  teleop::HumanOperatorParams human{};    ///< §12 operator (m_a 0.1 kg, b_a 2 N·s/m, k_a 300 N/m)
  bool lump_arm_mass = true;              ///< integrate m_m + m_a and apply F_h without the arm inertia
  bool handle_force_sensor = false;       ///< MasterMeasurement::has_handle_force (four-channel C3)
  std::vector<ClutchInterval> clutch;     ///< sorted, non-overlapping
  /// Path-guidance virtual fixture in S, rendered while engaged and added after the passivity controller.
  bool path_fixture_enabled = false;
  teleop::PathGuidanceFixture path_fixture{};
  /// Replay input: the operator's drive force of every tick (N, in M) as a previous run logged it
  /// (SessionSample::f_operator_drive). Empty = the operator model produces it. When given, the operator model is
  /// bypassed: tick n applies entry n to the device (F_h = drive − m_a·a_MH when the arm mass is lumped, as the
  /// model computes it), so a replay with the same scenario reproduces the logged run bit for bit. The session
  /// then lasts at most this many ticks.
  std::vector<Eigen::Vector3d> recorded_operator_drive_force;
};

/// The optional lateral particle plant of the slave side (contact/particle_pushing.h).
struct ParticlePlantParams {
  bool enabled = false;
  contact::ParticlePushingParams model{};                  ///< validated when enabled
  Eigen::Vector2d initial_p_PS = Eigen::Vector2d::Zero();  ///< particle centre at t = 0, m (S, sample plane)
};

struct SlaveSideParams {
  simulation::SlaveModelKind model = simulation::SlaveModelKind::kQuasiStatic;
  simulation::SlaveParams slave{};                 ///< tip–sample, cantilever, Z piezo (dynamic model)
  simulation::DynamicSlaveOptions dynamic_options{};
  int substeps = 1;                                ///< N slave sub-steps per control tick, in [1, 1000]
  LateralStageModel lateral_stage = LateralStageModel::kSecondOrder;
  actuators::SecondOrderParams lateral_dynamics{500.0, 0.7};  ///< X, Y closed-loop stage (§12)
  double surface_z_S = 0.0;                        ///< m, sample surface height in S
  bool use_force_sensor = true;                    ///< false: ideal k_c·δ read-out
  actuators::CantileverSensorParams sensor{};      ///< normal_spring_constant should equal k_c (calibration)
  bool sensor_noise = false;                       ///< false: noiseless transfer (σ ignored)
  ParticlePlantParams particle{};                  ///< lateral particle plant (default off)
};

/// Everything of one session, SI. Validated by Session's constructor (ValidateOrThrow).
struct SessionParams {
  double loop_rate_hz = 1000.0;  ///< control loop rate, Hz, in (0, 10 kHz]
  double duration_s = 0.0;       ///< s, >= 0; 0: the intention script's duration
  std::uint64_t seed = 1;        ///< the one scenario seed

  /// Where the operator wants the handle (m, in M). Its start is the initial handle position.
  teleop::IntentionScript intention{Eigen::Vector3d::Zero()};
  MasterSideParams master{};

  /// α_p, α_f, master and slave workspaces, force shaping. The controller's and the passivity controller's scale
  /// factors, the anchor offset and their sample periods are set from here and from loop_rate_hz.
  scaling::ScalingMapParams scaling{};
  /// Initial slave stage position p_ST (m, in S) onto which the initial handle position is anchored.
  Eigen::Vector3d initial_p_ST{0.0, 0.0, 5e-9};

  teleop::ControllerConfig controller{};  ///< kind + per-law params (§12: force-reflecting, b_v)
  bool passivity_controller = false;      ///< PC on (the observer always runs)
  teleop::PassivityParams passivity{};    ///< max_damping, min_velocity (scales/ΔT overridden)
  double passivity_tolerance_J = 1e-6;    ///< ε of "passive = min E_obs ≥ −ε", J (>= 0)

  teleop::InProcessLinkParams link{};     ///< delay ticks and loss per direction (seeds overridden)
  SlaveSideParams slave{};

  void ValidateOrThrow() const;
};

/// One record per tick, plain and trivially copyable, for a runner to log (CSV blocks, replay).
struct SessionSample {
  std::uint64_t sequence = 0;          ///< tick index n (= MasterCommand::sequence of this tick)
  double time_s = 0.0;                 ///< t_n + T: the end of the tick, s
  std::array<double, 3> p_MH{};        ///< true handle position at the end of the tick, m (M)
  std::array<double, 3> f_H_M{};       ///< master actuator force applied to the handle (saturated), N (M)
  std::array<double, 3> f_human{};     ///< operator's hand force on the handle, N (M)
  /// The force the operator applies to the device integration: F_h + m_a·ẍ_h with the arm mass lumped into the
  /// device (`lump_arm_mass`), else F_h. N (M). The replay input (MasterSideParams::recorded_operator_drive_force).
  std::array<double, 3> f_operator_drive{};
  std::array<double, 3> p_ST{};        ///< stage position at the end of the tick, m (S)
  std::array<double, 3> p_ST_reference{};  ///< stage reference used by the slave this tick, m (S)
  std::array<double, 3> f_T_S{};       ///< true tip force (0, lateral, k_c·δ), N (S), > 0 along z repulsive
  std::array<double, 3> f_T_S_measured{};  ///< sensor read-out sent to the master, N (S)
  double gap_m = 0.0;                  ///< d, m
  double deflection_m = 0.0;           ///< δ, m
  bool in_contact = false;
  bool neck_formed = false;
  bool clutch_engaged = true;
  bool feedback_fresh = false;         ///< a new SlaveFeedback arrived this master tick
  std::array<double, 3> energy_observed_J{};  ///< E_obs per axis (after the PC), J
  std::int32_t controller_status = 0;  ///< teleop::ControllerStatus
  std::int32_t passivity_status = 0;   ///< teleop::PassivityStatus
  std::int32_t device_status = 0;      ///< teleop::DeviceStatus or teleop::PhantomDeviceStatus
  std::int32_t slave_status = 0;       ///< simulation::SlaveStatus
  std::uint32_t slave_flags = 0;       ///< teleop::SlaveStatusFlag bits of the feedback sent
  std::int32_t num_slave_events = 0;   ///< slave events inside this tick
  std::array<double, 2> p_PS{};        ///< particle centre at the end of the tick, m (S plane; 0 without a particle)
  double push_force_N = 0.0;           ///< tip–particle push F of the last sub-step, N (>= 0)
  std::int32_t pushing_mode = 0;       ///< contact::PushingMode of the last sub-step
  std::array<double, 3> f_fixture_M{}; ///< virtual-fixture force added on the master, N (M)
  double fixture_deviation_m = 0.0;    ///< commanded tip's distance from the fixture path, m (S)
};
static_assert(std::is_trivially_copyable_v<SessionSample>);

/// Fixed-capacity ring of the newest samples (allocated at construction; Push never allocates).
class SampleRingBuffer {
 public:
  explicit SampleRingBuffer(std::size_t capacity);
  void Push(const SessionSample& sample) noexcept;
  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return buffer_.size(); }
  std::uint64_t total_pushed() const noexcept { return total_; }
  /// i-th oldest sample still held, i < size().
  const SessionSample& operator[](std::size_t i) const noexcept;
  void Clear() noexcept { size_ = 0; next_ = 0; total_ = 0; }

 private:
  std::vector<SessionSample> buffer_;
  std::size_t next_ = 0;
  std::size_t size_ = 0;
  std::uint64_t total_ = 0;
};

/// Running statistics of a session (updated per tick, no allocation).
struct SessionSummary {
  std::uint64_t num_ticks = 0;
  double simulated_time_s = 0.0;
  double slave_pull_off_force_N = 0.0;  ///< max adhesive −k_c·δ after the first contact (true force), N (≥ 0)
  double felt_pull_off_force_N = 0.0;   ///< max adhesive −f_H_M.z after the first contact arrived, N (≥ 0)
  bool jump_in_detected = false;        ///< the slave went into contact (or formed a neck) at least once
  double jump_in_time_s = 0.0;          ///< end of the slave tick in which it happened, s
  double slave_jump_in_force_N = 0.0;   ///< k_c·δ after − before the jump-in tick, N (< 0: a pull)
  double felt_jump_in_force_N = 0.0;    ///< most negative change of f_H_M.z within delay + 3 ticks of it, N
  int felt_jump_in_ticks = 0;           ///< ticks from the jump-in to that extreme
  double force_tracking_rms_N = 0.0;    ///< rms |α_f∘f_T_S − f_H_M| over engaged ticks (true tip force, same tick)
  double position_tracking_rms_m = 0.0; ///< rms |p_ST − (α_p∘p_MH + o_S)| over engaged ticks
  double position_tracking_max_m = 0.0; ///< max of the same
  Eigen::Vector3d position_tracking_rms_axis_m = Eigen::Vector3d::Zero();  ///< per axis
  double max_master_force_N = 0.0;      ///< max |f_H_M|
  double min_energy_observed_J = 0.0;   ///< min over ticks and axes of E_obs
  double dissipated_energy_J = 0.0;     ///< Σ over axes of the PC's E_PC
  bool passive = true;                  ///< min E_obs ≥ −ε
  std::uint64_t stale_feedback_ticks = 0;  ///< master ticks without a new feedback message
  std::uint64_t controller_saturated_ticks = 0;
  std::uint64_t device_saturated_ticks = 0;
  std::uint64_t slave_failures = 0;     ///< slave ticks that returned a failure status
  std::uint64_t commands_lost = 0;
  std::uint64_t feedback_lost = 0;
  double wall_time_s = 0.0;             ///< wall-clock time inside Step, s
  double real_time_factor = 0.0;        ///< simulated / wall time
};

/// Master side: operator + device + controller master half + master transport end.
class MasterSide {
 public:
  /// Builds from validated params (Session validates). `transport` must outlive this object.
  MasterSide(const SessionParams& params, teleop::MasterSideTransport* transport,
             const teleop::SlaveFeedback& initial_feedback);

  /// One master tick at t = sequence·T (see the file comment). noexcept, no allocation.
  void Tick() noexcept;

  // --- what the last tick did (for the sample) ---
  std::uint64_t sequence() const noexcept { return sequence_; }
  const Eigen::Vector3d& p_MH() const noexcept;   ///< true handle position after the tick, m
  const Eigen::Vector3d& f_A_M() const noexcept { return f_A_applied_; }  ///< applied actuator force, N
  const Eigen::Vector3d& f_human() const noexcept { return f_human_; }
  /// The force applied to the device integration this tick (see SessionSample::f_operator_drive), N.
  const Eigen::Vector3d& f_operator_drive() const noexcept { return f_drive_; }
  const teleop::ControllerOutput& controller_output() const noexcept { return controller_output_; }
  teleop::PassivityStatus passivity_status() const noexcept { return passivity_status_; }
  const teleop::PassivityState& passivity_state() const noexcept { return passivity_state_; }
  std::int32_t device_status() const noexcept { return device_status_; }
  bool clutch_engaged() const noexcept { return scaling_state_.engaged; }
  bool feedback_fresh() const noexcept { return feedback_fresh_; }
  /// Offset o_S of the current engagement, m.
  const Eigen::Vector3d& slave_offset() const noexcept { return scaling_state_.offset_S; }
  const scaling::ScalingMap& scaling_map() const noexcept { return scaling_; }
  const teleop::SlaveFeedback& last_feedback() const noexcept { return feedback_; }
  double time_step() const noexcept { return dt_; }
  /// The fixture force of the last tick (zero when the fixture is off or the clutch open).
  const teleop::FixtureForce& fixture_force() const noexcept { return fixture_force_; }

 private:
  bool ClutchEngaged(double t) const noexcept;

  double dt_;
  MasterDeviceKind device_kind_;
  bool lump_arm_mass_;
  bool handle_force_sensor_;
  std::vector<ClutchInterval> clutch_;
  teleop::IntentionScript intention_;
  teleop::HumanOperator human_;
  teleop::HumanOperatorState human_state_;
  std::unique_ptr<teleop::HapticDevice3> device_;
  std::unique_ptr<teleop::PhantomDevice> phantom_;
  teleop::HapticDevice3State device_state_{};
  teleop::PhantomDeviceState phantom_state_{};
  scaling::ScalingMap scaling_;
  scaling::ScalingMapState scaling_state_{};
  Eigen::Vector3d anchor_offset_;  // o_0, the controller's p_ST_offset
  std::unique_ptr<teleop::BilateralController> controller_;
  teleop::ScaledPassivityController passivity_;
  teleop::PassivityState passivity_state_{};
  teleop::MasterSideTransport* transport_;
  teleop::SlaveFeedback feedback_{};
  std::uint64_t sequence_ = 0;  // of the last tick
  std::uint64_t next_sequence_ = 0;
  bool feedback_fresh_ = false;
  Eigen::Vector3d f_human_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_drive_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> recorded_drive_;  // replay input, empty = the operator model
  double arm_mass_ = 0.0;
  Eigen::Vector3d f_A_applied_ = Eigen::Vector3d::Zero();
  teleop::ControllerOutput controller_output_{};
  teleop::PassivityStatus passivity_status_ = teleop::PassivityStatus::kPassive;
  std::int32_t device_status_ = 0;
  bool fixture_enabled_ = false;
  teleop::PathGuidanceFixture fixture_{};
  std::unique_ptr<teleop::VirtualFixtureRenderer> fixture_renderer_;
  teleop::FixtureForce fixture_force_{};
};

/// Slave side: slave plant + force sensor + slave servo + slave transport end.
class SlaveSide {
 public:
  /// Builds the plant and resets it at `params.initial_p_ST` (throws common::ValidationError if no equilibrium
  /// exists there). `transport` must outlive this object.
  SlaveSide(const SessionParams& params, teleop::SlaveSideTransport* transport);

  /// One slave tick from t = sequence·T to (sequence + 1)·T. noexcept, no allocation.
  void Tick() noexcept;

  /// The feedback the slave would publish for its current state (the initial one before the first tick).
  const teleop::SlaveFeedback& last_feedback() const noexcept { return feedback_; }
  const simulation::SlaveState& state() const noexcept { return output_.state; }
  const simulation::SlaveOutput& output() const noexcept { return output_; }
  const Eigen::Vector3d& p_ST() const noexcept { return p_ST_; }
  const Eigen::Vector3d& reference() const noexcept { return reference_; }
  /// True tip force (0, lateral, k_c·δ), N.
  Eigen::Vector3d CalcTrueTipForce() const noexcept;
  simulation::SlaveStatus status() const noexcept { return status_; }
  int num_events_last_tick() const noexcept { return events_last_tick_; }
  std::string_view failure_message() const noexcept;
  const simulation::SlaveModel& model() const noexcept { return *model_; }
  double time_step() const noexcept { return dt_; }
  bool particle_enabled() const noexcept { return particle_enabled_; }
  /// The particle plant's state (zero when the plant is off) and its last sub-step.
  const contact::ParticlePushState& particle_state() const noexcept { return particle_state_; }
  const contact::ParticlePushStep& last_push() const noexcept { return push_step_; }

 private:
  void ReadSensorAndFill(double time) noexcept;

  double dt_;
  int substeps_;
  double surface_z_;
  LateralStageModel lateral_model_;
  bool use_sensor_;
  bool sensor_noise_;
  scaling::WorkspaceBox slave_workspace_;
  std::unique_ptr<simulation::SlaveModel> model_;
  actuators::SecondOrderStepper lateral_stepper_;
  std::array<actuators::SecondOrderState, 2> lateral_state_{};
  actuators::CantileverSensorParams sensor_params_;
  actuators::CantileverSensorState sensor_state_;
  teleop::SlaveSideTransport* transport_;
  teleop::MasterCommand command_{};
  simulation::SlaveOutput output_{};
  simulation::SlaveStatus status_ = simulation::SlaveStatus::kOk;
  bool failed_ = false;
  Eigen::Vector3d reference_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_ST_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ST_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_measured_ = Eigen::Vector3d::Zero();
  std::uint32_t flags_ = 0;
  teleop::SlaveFeedback feedback_{};
  std::uint64_t sequence_ = 0;
  int events_last_tick_ = 0;
  bool particle_enabled_ = false;
  contact::ParticlePushingParams particle_model_{};
  contact::ParticlePushState particle_state_{};
  contact::ParticlePushStep push_step_{};
};

/// Owns the link and both sides; steps them at the loop rate and produces samples and the summary.
class Session {
 public:
  using SampleCallback = std::function<void(const SessionSample&)>;

  /// Validates `params` and builds everything (the only place that allocates). `ring` (optional, not owned,
  /// must outlive the session) receives every sample; so does `callback` (optional; it must not allocate if the
  /// caller needs an allocation-free loop).
  explicit Session(const SessionParams& params, SampleRingBuffer* ring = nullptr, SampleCallback callback = {});

  /// One loop tick: master tick, slave tick, sample, summary. noexcept, no allocation. Returns the sample.
  const SessionSample& Step() noexcept;
  /// Steps until `duration()` is reached (or `max_ticks`, if > 0). Returns the number of ticks run.
  std::uint64_t Run(std::uint64_t max_ticks = 0) noexcept;

  /// Number of ticks of the configured duration: ceil(duration·rate − 1e-6).
  std::uint64_t num_ticks_total() const noexcept { return total_ticks_; }
  bool finished() const noexcept { return summary_.num_ticks >= total_ticks_; }
  const SessionSample& last_sample() const noexcept { return sample_; }
  /// Summary so far (rms values finalised on every call).
  SessionSummary summary() const noexcept;

  const SessionParams& params() const noexcept { return params_; }
  const MasterSide& master() const noexcept { return *master_; }
  const SlaveSide& slave() const noexcept { return *slave_; }
  const teleop::InProcessLink& link() const noexcept { return *link_; }

 private:
  void UpdateSummary() noexcept;

  SessionParams params_;
  std::unique_ptr<teleop::InProcessLink> link_;
  std::unique_ptr<SlaveSide> slave_;
  std::unique_ptr<MasterSide> master_;
  SampleRingBuffer* ring_;
  SampleCallback callback_;
  SessionSample sample_{};
  SessionSummary summary_{};
  std::uint64_t total_ticks_ = 0;
  // summary accumulators
  double force_error_sq_sum_ = 0.0;
  double position_error_sq_sum_ = 0.0;
  Eigen::Vector3d position_error_sq_axis_ = Eigen::Vector3d::Zero();
  std::uint64_t position_error_count_ = 0;
  bool contact_seen_ = false;
  bool contact_arrived_ = false;
  std::uint64_t contact_arrival_tick_ = 0;
  double previous_cantilever_force_ = 0.0;
  double pre_jump_master_force_ = 0.0;
  std::uint64_t jump_tick_ = 0;
  std::uint64_t jump_window_ = 0;
};

/// The seeded substream generator of a named noise source: RandomGenerator(seed).Split(StreamId(name)).
common::RandomGenerator MakeSessionStream(std::uint64_t seed, std::string_view name) noexcept;

}  // namespace nanoteleop::session
