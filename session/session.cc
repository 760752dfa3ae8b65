#include "session/session.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <utility>

namespace nanoteleop::session {

namespace {

std::array<double, 3> ToArray(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
// A copy (not a Map), so every sum and product below runs the same Eigen code as on the SlaveSide's own vectors.
Eigen::Vector3d AsVector(const teleop::WireVector3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// What the session counts as lost on a direction: the loss chain, outages and a full in-flight store.
std::uint64_t LinkLost(const teleop::LinkDirectionStats& s) { return s.lost + s.lost_outage + s.overflow; }

template <typename Message>
void FillLinkSample(const teleop::EmulatedChannel<Message>& channel, double now_s, SessionLinkSample* out) {
  const teleop::LinkDirectionStats& stats = channel.stats();
  out->sent = stats.sent;
  out->delivered = stats.forwarded;
  out->lost = LinkLost(stats);
  out->newest_age_s = now_s - channel.newest_forwarded_timestamp_s();
}

double SessionDuration(const SessionParams& params) {
  return params.duration_s > 0.0 ? params.duration_s : params.intention.duration();
}

}  // namespace

struct Session::Impl {
  // What the summary accumulates between ticks.
  struct SummaryState {
    double force_error_sq_sum = 0.0;
    double position_error_sq_sum = 0.0;
    Eigen::Vector3d position_error_sq_axis = Eigen::Vector3d::Zero();
    std::uint64_t position_error_count = 0;
    bool contact_seen = false;
    double previous_cantilever_force = 0.0;
    double pre_jump_master_force = 0.0;
    std::uint64_t jump_tick = 0;
    std::uint64_t jump_window = 0;
    ForceTransparencyAccumulator transparency;
  };

  // `simulated_device`: build the device of params.master.device; else `device` is the caller's.
  Impl(const SessionParams& params, std::unique_ptr<teleop::MasterDevice> device, bool simulated_device,
       const SlavePeerFactory& make_slave, SampleRingBuffer* ring, SampleCallback callback);
  const SessionSample& Step() noexcept;
  void UpdateSummary() noexcept;

  const SessionParams params;
  teleop::ManualClock clock;  // the link's time: the start of the current tick, n·T
  std::unique_ptr<teleop::EmulatedInProcessLink> link;
  std::unique_ptr<SlavePeer> slave;
  std::unique_ptr<MasterSide> master;
  SampleRingBuffer* const ring;
  const SampleCallback callback;
  std::uint64_t total_ticks = 0;
  std::uint64_t ticks_stepped = 0;
  SessionSample sample{};
  SessionSummary summary{};
  SummaryState accumulated{};
  // The true network energy (SessionSample::energy_network_J) and the port values it continues from.
  const Eigen::Vector3d power_scale;  // α_f/α_p
  Eigen::Vector3d energy_network = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_p_MH = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_p_ST = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_f_T_S = Eigen::Vector3d::Zero();
};

Session::Impl::Impl(const SessionParams& session_params, std::unique_ptr<teleop::MasterDevice> device,
                    bool simulated_device, const SlavePeerFactory& make_slave, SampleRingBuffer* sample_ring,
                    SampleCallback sample_callback)
    : params((session_params.ValidateOrThrow(), session_params)),
      ring(sample_ring),
      callback(std::move(sample_callback)),
      power_scale(params.scaling.scale_factors.PowerScale()) {
  teleop::LinkParams link_params = params.link;
  const std::uint64_t link_seed = params.link_seed.value_or(params.seed);
  link_params.command.seed = MakeSessionStream(link_seed, "transport.command").key();
  link_params.feedback.seed = MakeSessionStream(link_seed, "transport.feedback").key();
  link = std::make_unique<teleop::EmulatedInProcessLink>(link_params, params.loop_rate_hz, params.loop_rate_hz, clock);
  slave = make_slave ? make_slave(params, &link->slave_side())
                     : std::make_unique<LocalSlavePeer>(params, &link->slave_side());
  if (simulated_device) device = MakeSessionMasterDevice(params);
  const SlaveTickRecord& initial = slave->record();
  master = std::make_unique<MasterSide>(params, std::move(device), &link->master_side(), initial.feedback);
  total_ticks = static_cast<std::uint64_t>(std::ceil(SessionDuration(params) * params.loop_rate_hz - 1e-6));
  if (!params.master.recorded_operator_drive_force.empty()) {
    total_ticks = std::min<std::uint64_t>(total_ticks, params.master.recorded_operator_drive_force.size());
  }
  accumulated.previous_cantilever_force = initial.cantilever_force_N;
  previous_p_MH = master->p_MH();
  previous_p_ST = AsVector(initial.p_ST);
  previous_f_T_S = AsVector(initial.f_T_S);
}

const SessionSample& Session::Impl::Step() noexcept {
  const auto start = std::chrono::steady_clock::now();
  // n·T as the master side computes its tick time, so that a delay of whole ticks arrives on its tick.
  clock.Set(static_cast<double>(ticks_stepped++) * master->time_step());
  master->Tick();
  slave->Tick();

  SessionSample& s = sample;
  const SlaveTickRecord& r = slave->record();
  s.sequence = master->sequence();
  s.time_s = static_cast<double>(master->sequence() + 1) * master->time_step();
  s.p_MH = ToArray(master->p_MH());
  s.f_H_M = ToArray(master->f_A_M());
  s.f_human = ToArray(master->f_human());
  s.f_operator_drive = ToArray(master->f_operator_drive());
  s.p_ST = r.p_ST;
  s.p_ST_reference = r.reference;
  s.f_T_S = r.f_T_S;
  s.f_T_S_measured = r.feedback.f_T_S;
  s.gap_m = r.gap_m;
  s.deflection_m = r.deflection_m;
  s.in_contact = r.in_contact;
  s.neck_formed = r.neck_formed;
  s.clutch_engaged = master->clutch_engaged();
  s.feedback_fresh = master->feedback_fresh();
  s.energy_observed_J = ToArray(master->passivity_state().energy_J);
  s.controller_status = static_cast<std::int32_t>(master->controller_output().status);
  s.passivity_status = static_cast<std::int32_t>(master->passivity_status());
  s.device_status = master->device_status().code;
  s.slave_status = r.slave_status;
  s.slave_flags = r.feedback.status_flags;
  s.num_slave_events = r.num_events;
  s.p_PS = r.p_PS;
  s.push_force_N = r.push_force_N;
  s.pushing_mode = r.pushing_mode;
  s.f_fixture_M = ToArray(master->fixture_force().f_A_M);
  s.fixture_deviation_m = master->fixture_force().deviation_m;
  s.f_T_S_model = ToArray(master->local_model_force());
  s.model_gradient = ToArray(master->local_model_gradient());
  s.safety_master_mode = static_cast<std::int32_t>(master->safety_state().mode);
  s.safety_feedback_link = static_cast<std::int32_t>(master->watchdog_state().state);
  FillLinkSample(link->command_channel(), s.time_s, &s.command_link);
  FillLinkSample(link->feedback_channel(), s.time_s, &s.feedback_link);
  // E_net: the master port's work −f_A_M·Δp_MH in, the environment port's (α_f/α_p)·F_e·Δp_ST out (F_e = −f_T_S).
  const Eigen::Vector3d f_T_S = AsVector(r.f_T_S);
  const Eigen::Vector3d p_ST = AsVector(r.p_ST);
  energy_network += -master->f_A_M().cwiseProduct(master->p_MH() - previous_p_MH) +
                    power_scale.cwiseProduct((0.5 * (f_T_S + previous_f_T_S)).cwiseProduct(p_ST - previous_p_ST));
  previous_p_MH = master->p_MH();
  previous_p_ST = p_ST;
  previous_f_T_S = f_T_S;
  s.energy_network_J = ToArray(energy_network);

  UpdateSummary();
  summary.wall_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (ring != nullptr) ring->Push(s);
  if (callback) callback(s);
  return s;
}

void Session::Impl::UpdateSummary() noexcept {
  SessionSummary& m = summary;
  SummaryState& a = accumulated;
  const SessionSample& s = sample;
  const scaling::ScaleFactors& scales = params.scaling.scale_factors;
  const SlaveTickRecord& r = slave->record();
  const Eigen::Vector3d f_A = master->f_A_M();
  const Eigen::Vector3d f_T = AsVector(r.f_T_S);
  const double cantilever_force = f_T.z();
  const std::uint64_t n = m.num_ticks;
  ++m.num_ticks;
  m.simulated_time_s = s.time_s;

  if (master->clutch_engaged()) {
    a.force_error_sq_sum += (scales.master_newtons_per_tip_newton.cwiseProduct(f_T) - f_A).squaredNorm();
    const Eigen::Vector3d error =
        AsVector(r.p_ST) - (scales.slave_meters_per_master_meter.cwiseProduct(master->p_MH()) + master->slave_offset());
    a.position_error_sq_sum += error.squaredNorm();
    a.position_error_sq_axis += error.cwiseAbs2();
    ++a.position_error_count;
    m.position_tracking_max_m = std::max(m.position_tracking_max_m, error.norm());
    if (s.in_contact || s.neck_formed || s.push_force_N > 0.0) a.transparency.Add(scales.master_newtons_per_tip_newton.cwiseProduct(f_T), f_A);
  }
  m.max_master_force_N = std::max(m.max_master_force_N, f_A.norm());

  // Jump-in: the first tick in which the slave is in contact or has formed a neck.
  if (!a.contact_seen && (s.in_contact || s.neck_formed)) {
    a.contact_seen = true;
    m.jump_in_detected = true;
    m.jump_in_time_s = s.time_s;
    m.slave_jump_in_force_N = cantilever_force - a.previous_cantilever_force;
    a.jump_tick = n;
    a.pre_jump_master_force = f_A.z();  // this tick's master force was computed before the jump was known
    const auto& link = params.link;
    const double round_trip_s =
        link.command.delay_s + link.command.jitter_s + link.feedback.delay_s + link.feedback.jitter_s;
    a.jump_window = static_cast<std::uint64_t>(std::ceil(round_trip_s * params.loop_rate_hz - 1e-9)) + 3;
  } else if (a.contact_seen) {
    if (n <= a.jump_tick + a.jump_window) {
      const double change = f_A.z() - a.pre_jump_master_force;
      if (change < m.felt_jump_in_force_N) {
        m.felt_jump_in_force_N = change;
        m.felt_jump_in_ticks = static_cast<int>(n - a.jump_tick);
      }
    }
    m.slave_pull_off_force_N = std::max(m.slave_pull_off_force_N, -cantilever_force);
    m.felt_pull_off_force_N = std::max(m.felt_pull_off_force_N, -f_A.z());
  }
  a.previous_cantilever_force = cantilever_force;

  const teleop::PassivityState& ps = master->passivity_state();
  m.min_energy_observed_J = std::min(m.min_energy_observed_J, ps.energy_J.minCoeff());
  if (params.passivity_method == teleop::PassivityMethod::kTwoPort) {
    m.dissipated_master_J = master->two_port_state().dissipated_J.sum();
    m.dissipated_slave_J = AsVector(r.two_port_dissipated_J).sum();
  } else {
    m.dissipated_master_J = ps.dissipated_J.sum();
  }
  m.dissipated_energy_J = m.dissipated_master_J + m.dissipated_slave_J;
  m.passive = m.min_energy_observed_J >= -params.passivity_tolerance_J;
  m.min_energy_network_J = std::min(m.min_energy_network_J, energy_network.minCoeff());
  if (!master->feedback_fresh()) ++m.stale_feedback_ticks;
  if (master->controller_output().status == teleop::ControllerStatus::kSaturated) ++m.controller_saturated_ticks;
  if (master->device_status().force_saturated) ++m.device_saturated_ticks;
  if (r.slave_status != 0) ++m.slave_failures;
}

Session::Session(const SessionParams& params, SampleRingBuffer* ring, SampleCallback callback)
    : impl_(std::make_unique<Impl>(params, nullptr, true, SlavePeerFactory{}, ring, std::move(callback))) {}

Session::Session(const SessionParams& params, std::unique_ptr<teleop::MasterDevice> device, SampleRingBuffer* ring,
                 SampleCallback callback)
    : impl_(std::make_unique<Impl>(params, std::move(device), false, SlavePeerFactory{}, ring, std::move(callback))) {}

Session::Session(const SessionParams& params, const SlavePeerFactory& make_slave, SampleRingBuffer* ring,
                 SampleCallback callback)
    : impl_(std::make_unique<Impl>(params, nullptr, true, make_slave, ring, std::move(callback))) {}

Session::~Session() = default;

const SessionSample& Session::Step() noexcept { return impl_->Step(); }

std::uint64_t Session::Run(std::uint64_t max_ticks) noexcept {
  std::uint64_t n = 0;
  while (!finished() && (max_ticks == 0 || n < max_ticks)) {
    Step();
    ++n;
  }
  return n;
}

std::uint64_t Session::num_ticks_total() const noexcept { return impl_->total_ticks; }
bool Session::finished() const noexcept { return impl_->summary.num_ticks >= impl_->total_ticks; }
const SessionSample& Session::last_sample() const noexcept { return impl_->sample; }

SessionSummary Session::summary() const noexcept {
  SessionSummary m = impl_->summary;
  const Impl::SummaryState& a = impl_->accumulated;
  if (a.position_error_count > 0) {
    const double count = static_cast<double>(a.position_error_count);
    m.force_tracking_rms_N = std::sqrt(a.force_error_sq_sum / count);
    m.position_tracking_rms_m = std::sqrt(a.position_error_sq_sum / count);
    m.position_tracking_rms_axis_m = (a.position_error_sq_axis / count).cwiseSqrt();
  }
  m.transparency = a.transparency.Result();
  m.transparency_ticks = a.transparency.count();
  m.command_link = impl_->link->command_channel().stats();
  m.feedback_link = impl_->link->feedback_channel().stats();
  m.commands_lost = LinkLost(m.command_link);
  m.feedback_lost = LinkLost(m.feedback_link);
  m.real_time_factor = m.wall_time_s > 0.0 ? m.simulated_time_s / m.wall_time_s : 0.0;
  return m;
}

const SessionParams& Session::params() const noexcept { return impl_->params; }
const MasterSide& Session::master() const noexcept { return *impl_->master; }
MasterSide& Session::mutable_master() noexcept { return *impl_->master; }
const SlavePeer& Session::slave_peer() const noexcept { return *impl_->slave; }
const SlaveTickRecord& Session::slave_record() const noexcept { return impl_->slave->record(); }
const SlaveSide& Session::slave() const noexcept { return *impl_->slave->local(); }
const teleop::EmulatedInProcessLink& Session::link() const noexcept { return *impl_->link; }

}  // namespace nanoteleop::session
