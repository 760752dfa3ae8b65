#include "teleop/controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <new>

#include "common/validation.h"
#include "teleop/force_filter.h"
#include "teleop/master_control.h"
#include "teleop/passivity.h"
#include "teleop/transport.h"
#include "teleop/virtual_fixture.h"

// --- allocation guard: every global operator new of this binary is counted while g_count_allocations is set -------
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
void* CountedAllocate(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
}  // namespace
void* operator new(std::size_t size) { return CountedAllocate(size); }
void* operator new[](std::size_t size) { return CountedAllocate(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace nanoteleop::teleop {
namespace {

class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_count_allocations = true;
  }
  ~AllocationCounter() { g_count_allocations = false; }
  long count() const { return g_allocations.load(); }
};

scaling::ScaleFactors Esrf() {
  scaling::ScaleFactors s;
  s.slave_meters_per_master_meter = Eigen::Vector3d(1e-5, 1e-5, 1e-6);
  s.master_newtons_per_tip_newton = Eigen::Vector3d::Constant(1e8);
  return s;
}

SlaveFeedback Feedback(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& f,
                       std::uint64_t sequence = 1, double t = 0.0) {
  SlaveFeedback s;
  s.sequence = sequence;
  s.timestamp_s = t;
  s.p_ST = ToWire(p);
  s.v_ST = ToWire(v);
  s.f_T_S = ToWire(f);
  return s;
}

MasterMeasurement Master(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t = 0.0) {
  MasterMeasurement m;
  m.timestamp_s = t;
  m.p_MH = p;
  m.v_MH = v;
  return m;
}

constexpr double kDt = 1e-3;

TEST(ForceReflectingServo, SignsFollowTheAfmConvention) {
  ForceReflectingParams p;
  p.common.scales = Esrf();
  p.virtual_damping = Eigen::Vector3d::Constant(0.5);
  ForceReflectingServo law(p);
  ForceReflectingServo::State state;
  const auto master = Master(Eigen::Vector3d(1e-3, 0, -2e-3), Eigen::Vector3d(0, 0, 0.01));
  // Repulsive 1 nN on the tip (+z) and 2 nN lateral.
  const auto out = law.Update(master, Feedback(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d(2e-9, 0, 1e-9)), kDt, &state);
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  // V16 (docs/models.md §11): 1 nN → 0.1 N, pushing the hand away from the sample (+z); minus b_v·v. Tolerance: a
  // few ulps.
  EXPECT_NEAR(out.f_A_M.z(), 0.1 - 0.5 * 0.01, 1e-15);
  EXPECT_NEAR(out.f_A_M.x(), 0.2, 1e-15);
  // Slave reference α_p∘p_MH: 1 mm → 10 nm in x, −2 mm → −2 nm in z.
  EXPECT_NEAR(out.slave.p_ST_reference.x(), 1e-8, 1e-22);
  EXPECT_NEAR(out.slave.p_ST_reference.z(), -2e-9, 1e-22);
  EXPECT_NEAR(out.slave.v_ST_reference.z(), 1e-8, 1e-22);
  // Adhesion (−) pulls the hand in.
  const auto pull = law.Update(Master(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
                               Feedback(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -25e-9)),
                               kDt, &state);
  EXPECT_NEAR(pull.f_A_M.z(), -2.5, 1e-14);  // §9.5: 25 nN pull-off felt as 2.5 N
}

TEST(PositionPositionController, PdBothSides) {
  PositionPositionParams p;
  p.common.scales = Esrf();
  PositionPositionController law(p);
  PositionPositionController::State state;
  // Slave lags: master at 1 mm in z (→ 1 nm reference), slave at 0.5 nm.
  const auto out = law.Update(Master(Eigen::Vector3d(0, 0, 1e-3), Eigen::Vector3d::Zero()),
                              Feedback(Eigen::Vector3d(0, 0, 0.5e-9), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
                              kDt, &state);
  // Master error (0.5 nm/1e-6 − 1 mm) = −0.5 mm → −K_m·0.5 mm; slave error +0.5 nm → K_s·0.5 nm.
  EXPECT_NEAR(out.f_A_M.z(), -200.0 * 0.5e-3, 1e-12);
  EXPECT_NEAR(out.slave.f_S_actuator.z(), 2.0 * 0.5e-9, 1e-22);
}

TEST(FourChannelController, StaticEquilibriumIsExactlyScaled) {
  // At rest (v = a = 0) the channels give, for any PD gains, F_h = −α_f·f_T_S (derivation in the test body):
  //   master 0 = F_h + F_a, F_a = K_m·e_m + α_f·f;  slave 0 = F_sa + f, F_sa = K_s·e_s + F_h/α_f;  e_m = −e_s/α_p.
  FourChannelParams p;
  p.common.scales = Esrf();
  FourChannelController law(p);
  const double alpha_p = 1e-6, alpha_f = 1e8, k_m = p.master_pd_stiffness.z(), k_s = p.slave_pd_stiffness.z();
  const double f = 3e-9;  // repulsive tip force
  const double f_h = -alpha_f * f;
  const double e_s = -(f_h / alpha_f + f) / k_s;  // = 0
  const double x_m = 2e-3, x_s = alpha_p * x_m - e_s;
  FourChannelController::State state;
  auto master = Master(Eigen::Vector3d(0, 0, x_m), Eigen::Vector3d::Zero());
  master.has_handle_force = true;
  master.f_H_M = Eigen::Vector3d(0, 0, f_h);
  const auto out = law.Update(master, Feedback(Eigen::Vector3d(0, 0, x_s), Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d(0, 0, f)), kDt, &state);
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_NEAR(f_h + out.f_A_M.z(), 0.0, 1e-12 + 1e-12 * k_m);       // master in equilibrium
  EXPECT_NEAR(out.slave.f_S_actuator.z() + f, 0.0, 1e-20);           // slave in equilibrium
  master.has_handle_force = false;
  EXPECT_EQ(law.Update(master, Feedback(Eigen::Vector3d(0, 0, x_s), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, f)),
                       kDt, &state).status,
            ControllerStatus::kMissingHandleForce);
}

TEST(FourChannelController, AccelerationFeedforwardUsesModelMass) {
  FourChannelParams p;
  p.common.scales = Esrf();
  p.acceleration_filter_hz = 1e6;  // a ≈ raw backward difference: 1 − e^{−2π·1e6·1e-3} = 1 − 1e-2729 → exactly 1
  FourChannelController law(p);
  FourChannelController::State state;
  const auto fb = Feedback(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1, 0.0);
  law.Update(Master(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), fb, kDt, &state);
  // Master accelerates 1 m/s² in z over one tick: slave feed-forward α_p·m̂_s·a plus α_p·b̂_s·v and the PD on the
  // velocity error: α_p·(m̂_s·a + b̂_s·v) + B_s·(α_p·v − 0).
  const double v = 1e-3;
  const auto out = law.Update(Master(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, v)), fb, kDt, &state);
  const double expected = 1e-6 * (1e-9 * 1.0 + 1e-6 * v) + 1e-5 * (1e-6 * v);
  EXPECT_NEAR(out.slave.f_S_actuator.z(), expected, 1e-12 * expected);
}

TEST(FourChannelController, ObserverModeDropsTheAccelerationTermsAndTheHandForce) {
  // acceleration_estimate = observer (controller.h (c)): F_a = K_m·e_m + B_m·ė_m + α_f·f_T_S,
  // F_sa = K_s·e_s + B_s·ė_s + α_p·b̂_s·v_m, whatever the accelerations and the hand force.
  FourChannelParams p;
  p.common.scales = Esrf();
  p.acceleration_estimate = AccelerationEstimate::kObserver;
  FourChannelController law(p);
  FourChannelController::State state;
  const double alpha_p = 1e-6, alpha_f = 1e8, v = 1e-3, x_m = 2e-3, x_s = 1.5e-9, v_s = 0.4e-9, f = 3e-9;
  auto master = Master(Eigen::Vector3d(0, 0, x_m), Eigen::Vector3d::Zero());
  master.has_handle_force = true;
  master.f_H_M = Eigen::Vector3d(0, 0, -0.3);
  const auto fb = Feedback(Eigen::Vector3d(0, 0, x_s), Eigen::Vector3d(0, 0, v_s), Eigen::Vector3d(0, 0, f), 1, 0.0);
  law.Update(master, fb, kDt, &state);
  master.v_MH = Eigen::Vector3d(0, 0, v);  // a jump of v in one tick: 1 m/s², which the differentiator would use
  const auto out = law.Update(master, fb, kDt, &state);
  EXPECT_EQ(out.status, ControllerStatus::kOk);  // F_h is not used: no kMissingHandleForce either way
  const double f_a = p.master_pd_stiffness.z() * (x_s / alpha_p - x_m) + p.master_pd_damping.z() * (v_s / alpha_p - v) +
                     alpha_f * f;  // the first H_f sample is primed: f passes unchanged
  EXPECT_NEAR(out.f_A_M.z(), f_a, 1e-12 * std::abs(f_a));
  const double f_ff = alpha_p * p.slave_damping.z() * v;
  EXPECT_NEAR(out.slave.f_S_feedforward.z(), f_ff, 1e-12 * f_ff);
  const double f_sa = p.slave_pd_stiffness.z() * (alpha_p * x_m - x_s) + p.slave_pd_damping.z() * (alpha_p * v - v_s) +
                      f_ff;
  EXPECT_NEAR(out.slave.f_S_actuator.z(), f_sa, 1e-12 * std::abs(f_sa));
  EXPECT_EQ(ParseAccelerationEstimate("observer"), AccelerationEstimate::kObserver);
  EXPECT_EQ(AccelerationEstimateName(AccelerationEstimate::kDifferentiator), "differentiator");
  EXPECT_THROW(ParseAccelerationEstimate("kalman"), common::ValidationError);
}

TEST(VirtualCouplingController, ReducesToForceReflectionWithoutCoupling) {
  VirtualCouplingParams vp;
  vp.common.scales = Esrf();
  vp.coupling_stiffness.setZero();
  vp.coupling_damping.setZero();
  vp.feedforward_fraction = 1.0;
  ForceReflectingParams fp;
  fp.common.scales = Esrf();
  fp.virtual_damping.setZero();
  VirtualCouplingController vc(vp);
  ForceReflectingServo fr(fp);
  VirtualCouplingController::State vs;
  ForceReflectingServo::State fs;
  const auto m = Master(Eigen::Vector3d(1e-3, 2e-3, 3e-3), Eigen::Vector3d(0.1, 0.2, 0.3));
  const auto s = Feedback(Eigen::Vector3d(1e-9, 0, 2e-9), Eigen::Vector3d::Zero(), Eigen::Vector3d(1e-9, -1e-9, 5e-9));
  EXPECT_TRUE(vc.Update(m, s, kDt, &vs).f_A_M.isApprox(fr.Update(m, s, kDt, &fs).f_A_M, 1e-15));
  // With the spring: −K_vc·(p_MH − p_ST/α_p).
  vp.coupling_stiffness = Eigen::Vector3d::Constant(300.0);
  vp.feedforward_fraction = 0.0;
  VirtualCouplingController spring(vp);
  const auto out = spring.Update(m, s, kDt, &vs);
  EXPECT_NEAR(out.f_A_M.z(), -300.0 * (3e-3 - 2e-9 / 1e-6), 1e-12);
}

TEST(Controllers, FactoryByNameAndValidationMessages) {
  ControllerConfig config;
  config.force_reflecting.common.scales = Esrf();
  for (const char* name : {"force_reflecting", "position_position", "four_channel", "virtual_coupling"}) {
    const auto controller = MakeBilateralController(name, config);
    EXPECT_EQ(ControllerKindName(controller->kind()), name);
  }
  EXPECT_THAT([] { ParseControllerKind("wave_variables"); },
              ::testing::ThrowsMessage<common::ValidationError>(
                  ::testing::StrEq("controller.kind (\"wave_variables\") must be one of force_reflecting, "
                                   "position_position, four_channel, virtual_coupling")));
  config.kind = ControllerKind::kForceReflecting;
  config.force_reflecting.virtual_damping.y() = -1.0;
  try {
    MakeBilateralController(config);
    FAIL();
  } catch (const common::ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("force_reflecting.virtual_damping.y"), std::string::npos) << e.what();
  }
  config.force_reflecting.virtual_damping.y() = 0.0;
  config.force_reflecting.common.scales.slave_meters_per_master_meter.z() = 0.0;
  EXPECT_THROW(MakeBilateralController(config), common::ValidationError);
}

TEST(Controllers, StatusOnBadInputFaultStaleAndSaturation) {
  ControllerConfig config;
  config.force_reflecting.common.max_master_force_N = 3.0;
  config.force_reflecting.common.stale_feedback_timeout_s = 0.01;
  auto controller = MakeBilateralController(config);
  const auto fb = Feedback(Eigen::Vector3d(0, 0, 1e-9), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1e-9), 1, 0.0);
  auto m = Master(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
  EXPECT_EQ(controller->Update(m, fb, 0.0).status, ControllerStatus::kInvalidInput);
  m.p_MH.x() = std::numeric_limits<double>::quiet_NaN();
  const auto bad = controller->Update(m, fb, kDt);
  EXPECT_EQ(bad.status, ControllerStatus::kInvalidInput);
  EXPECT_EQ(bad.f_A_M, Eigen::Vector3d::Zero());
  EXPECT_EQ(bad.slave.p_ST_reference.z(), 1e-9);  // hold the slave where it is
  m.p_MH.x() = 0.0;
  auto fault = fb;
  fault.status_flags = kSlaveFault;
  EXPECT_EQ(controller->Update(m, fault, kDt).status, ControllerStatus::kSlaveFault);
  m.timestamp_s = 0.02;  // 20 ms newer than the feedback
  EXPECT_EQ(controller->Update(m, fb, kDt).status, ControllerStatus::kStaleFeedback);
  m.timestamp_s = 0.0;
  auto strong = fb;
  strong.f_T_S = ToWire(Eigen::Vector3d(0, 0, 1e-7));  // 100 nN → 10 N > 3 N limit
  const auto sat = controller->Update(m, strong, kDt);
  EXPECT_EQ(sat.status, ControllerStatus::kSaturated);
  EXPECT_EQ(sat.f_A_M.z(), 3.0);
}

/// Drives every per-tick component for many ticks with the allocation counter armed.
TEST(AllocationGuard, NoControllerPassivityFilterTransportOrFixtureTickAllocates) {
  ControllerConfig config;
  config.force_reflecting.force_filter.kind = ForceFilterKind::kButterworth2;
  config.four_channel.force_filter.kind = ForceFilterKind::kFirstOrder;
  config.virtual_coupling.force_filter.kind = ForceFilterKind::kFirstOrder;
  std::unique_ptr<BilateralController> controllers[4];
  const ControllerKind kinds[4] = {ControllerKind::kForceReflecting, ControllerKind::kPositionPosition,
                                   ControllerKind::kFourChannel, ControllerKind::kVirtualCoupling};
  for (int i = 0; i < 4; ++i) {
    config.kind = kinds[i];
    controllers[i] = MakeBilateralController(config);
  }
  const ScaledPassivityController pc(PassivityParams{});
  PassivityState pc_state;
  InProcessLink link(InProcessLinkParams{ChannelParams{3, 0.1, 1}, ChannelParams{3, 0.1, 2}});
  const MovingAverage average(MovingAverageParams{16, kDt});
  MovingAverage::State average_state;
  const VirtualFixtureRenderer renderer(scaling::ScaleFactors{}, Eigen::Vector3d::Zero());
  PathGuidanceFixture path;
  path.vertex_count = 3;
  path.vertices_S[1] = Eigen::Vector3d(1e-8, 0, 0);
  path.vertices_S[2] = Eigen::Vector3d(1e-8, 1e-8, 0);
  const MasterControlLaw admittance(MasterControlParams{MasterControlMode::kClosedLoopAdmittance});
  MasterControlState admittance_state;

  SlaveFeedback feedback;
  MasterCommand command;
  double checksum = 0.0;
  long allocations = 0;
  {
    AllocationCounter counter;
    for (int n = 0; n < 20000; ++n) {
      const double t = n * kDt;
      auto m = Master(Eigen::Vector3d(1e-3 * std::sin(t), 0, 1e-3 * std::cos(3 * t)), Eigen::Vector3d(1e-3, 0, 0), t);
      m.has_handle_force = (n % 2) == 0;
      m.f_H_M = Eigen::Vector3d(0.1, 0, -0.1);
      SlaveFeedback sent = Feedback(1e-6 * m.p_MH, 1e-6 * m.v_MH, Eigen::Vector3d(0, 0, 1e-9 * std::sin(t)),
                                    static_cast<std::uint64_t>(n), t);
      link.slave_side().SendFeedback(sent);
      link.master_side().ReceiveLatestFeedback(&feedback);
      for (auto& controller : controllers) {
        const ControllerOutput out = controller->Update(m, feedback, kDt);
        const PassivityOutput po = pc.Update(out.f_A_M, m.v_MH, AsEigen(feedback.f_T_S), AsEigen(feedback.v_ST), &pc_state);
        checksum += po.f_A_M.sum();
        command = MakeMasterCommand(static_cast<std::uint64_t>(n), m, out);
      }
      link.master_side().SendCommand(command);
      link.slave_side().ReceiveLatestCommand(&command);
      checksum += average.Update(AsEigen(feedback.f_T_S), &average_state).z();
      checksum += renderer.RenderOnMaster(path, m.p_MH, m.v_MH).f_A_M.sum();
      MasterControlInput in;
      in.p_MH = m.p_MH;
      in.has_handle_force = true;
      in.f_H_M = m.f_H_M;
      checksum += admittance.Update(in, &admittance_state).f_A_M.sum();
    }
    allocations = counter.count();
  }
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_EQ(allocations, 0);
}

TEST(AllocationGuard, TheGuardCanFail) {
  long allocations = 0;
  {
    AllocationCounter counter;
    void* p = ::operator new(sizeof(double));  // a direct call cannot be elided, unlike a new-expression
    ::operator delete(p);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 1);
}

}  // namespace
}  // namespace nanoteleop::teleop
