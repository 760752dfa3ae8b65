#include "simulation/slave_plant.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "actuators/cantilever_dynamics.h"
#include "sim_test_params.h"
#include "simulation/dynamic_slave.h"

namespace nanoteleop::simulation {
namespace {

// The analytic Jacobian against central differences, in every mode. Truncation of the central difference is
// O(h²·f'''): with h = 1e-6 of each state's scale (1 nm, 1 nm/µs) the relative error is ~1e-10 on smooth parts;
// we allow 1e-6 of the row's largest entry (the force law is evaluated away from its kinks).
void CheckJacobian(SlavePlant& plant, std::vector<double> y, double t) {
  const int n = plant.size();
  std::vector<double> jac(static_cast<std::size_t>(n * n), 0.0);
  ASSERT_EQ(plant.CalcJacobian(t, y, jac), OdeStatus::kOk);
  std::vector<double> fp(static_cast<std::size_t>(n)), fm(static_cast<std::size_t>(n));
  const std::array<double, 6> scale = {1e-9, 1e-3, 1e-9, 1e-3, 1e-9, 1e-3};
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * scale[static_cast<std::size_t>(j)];
    std::vector<double> yp = y, ym = y;
    yp[static_cast<std::size_t>(j)] += h;
    ym[static_cast<std::size_t>(j)] -= h;
    ASSERT_EQ(plant.CalcTimeDerivatives(t, yp, fp), OdeStatus::kOk);
    ASSERT_EQ(plant.CalcTimeDerivatives(t, ym, fm), OdeStatus::kOk);
    for (int i = 0; i < n; ++i) {
      double row_max = 0.0;
      for (int k = 0; k < n; ++k) row_max = std::max(row_max, std::abs(jac[static_cast<std::size_t>(i * n + k)]));
      const double fd = (fp[static_cast<std::size_t>(i)] - fm[static_cast<std::size_t>(i)]) / (2 * h);
      EXPECT_NEAR(jac[static_cast<std::size_t>(i * n + j)], fd, 1e-6 * row_max + 1e-12)
          << "∂f" << i << "/∂y" << j << " at gap " << y[2];
    }
  }
}

TEST(SlavePlantTest, AnalyticJacobianMatchesDifferences) {
  SlaveParams params = testing::Slave(0.2, true);
  params.lateral_mode = true;
  params.cantilever.damping_reference = actuators::DampingReference::kRelativeToBase;
  params.tip_sample.interaction.viscous_enabled = true;
  params.tip_sample.interaction.viscous.sample_viscosity = 100.0;
  SlavePlant plant(params);
  plant.SetCommandRamp(0.0, 3e-9, 1e-5, 2e-9);
  ASSERT_EQ(plant.size(), 6);
  // Out of contact, no neck; out of contact with a neck; in contact with a neck (viscous damping active).
  CheckJacobian(plant, {3e-9, -1e-6, 2.5e-9, -2e-4, 1e-10, 1e-5}, 2e-6);
  plant.SetModes({false, {true}});
  CheckJacobian(plant, {1e-9, -1e-6, 0.8e-9, -2e-4, 0.0, 0.0}, 2e-6);
  plant.SetModes({true, {true}});
  CheckJacobian(plant, {-1e-9, 1e-6, 0.1e-9, 3e-4, 0.0, 0.0}, 2e-6);
  // Ideal piezo: no piezo states in the Jacobian.
  params.piezo.ideal = true;
  params.lateral_mode = false;
  SlavePlant ideal(params);
  ideal.SetCommandRamp(0.0, 3e-9, 1e-5, 2e-9);
  CheckJacobian(ideal, {3e-9, 0.0, 2.5e-9, -2e-4}, 2e-6);
}

// Mode locking: the out-of-contact branch is continued linearly below a0, the contact branch held above a0, and
// both agree with the physical force on their own side (identical code path: exact).
TEST(SlavePlantTest, ModeLockedForce) {
  SlavePlant plant(testing::Slave(0.1, false));
  const double a0 = plant.tip_sample().contact_gap();
  const auto at_a0 = plant.CalcPhysicalForce(false, false, a0, 0.0);
  plant.SetModes({false, {}});
  EXPECT_EQ(plant.CalcTipForce(1e-9, 0.0).force, plant.CalcPhysicalForce(false, false, 1e-9, 0.0).force);
  const auto below = plant.CalcTipForce(a0 - 1e-12, 0.0);
  EXPECT_NEAR(below.force, at_a0.force - at_a0.gradient * 1e-12, 1e-12 * std::abs(at_a0.force));
  EXPECT_EQ(below.gradient, at_a0.gradient);
  plant.SetModes({true, {}});
  EXPECT_EQ(plant.CalcTipForce(0.1e-9, 0.0).force, plant.CalcPhysicalForce(false, false, 0.1e-9, 0.0).force);
  const auto above = plant.CalcTipForce(a0 + 1e-12, 0.0);
  EXPECT_NEAR(above.force, at_a0.force, 1e-9 * std::abs(at_a0.force));  // F_vdW(a0), Hertz term → 0 at a0
  EXPECT_EQ(above.gradient, 0.0);
  // A trial state far past the switching surface is refused as recoverable.
  std::vector<double> y = {0.0, 0.0, a0 + 0.2 * a0, 0.0}, f(4);
  EXPECT_EQ(plant.CalcTimeDerivatives(0.0, y, f), OdeStatus::kRecoverable);
}

class FreeCantileverTest : public ::testing::TestWithParam<double> {};

// The plant's free cantilever (1 µm from the surface: F_ts = −AR/(6d²) ≈ 2e-16 N, a static offset of 1e-15 m and a
// stiffness change of 4e-10 N/m, i.e. a relative frequency change of 1e-9 — below what is tested) released from
// 5 nm of deflection, against actuators::CalcDampedOscillatorResponse with ω0 and ζ = 1/(2Q). Tolerance as in
// cvode_integrator_test: N_steps·(rtol·|y| + atol), |y| = 1 µm being the tip position, plus the 1e-15 m offset.
TEST_P(FreeCantileverTest, MatchesClosedForm) {
  const double q = GetParam();
  SlaveParams params = testing::Slave(0.2, false, 13e3, q);
  params.piezo.ideal = true;
  SlavePlant plant(params);
  const double z = 1e-6;
  plant.SetCommandRamp(0.0, z, 0.0, z);
  DynamicSlaveOptions options;
  options.relative_tolerance = 1e-10;
  options.position_tolerance = 1e-15;
  options.max_order = 0;  // free flight: no stiff contact mode, full BDF order
  CvodeIntegrator integrator(plant.MakeOdeSystem(), plant.MakeCvodeOptions(options));
  const double x0 = 5e-9;
  std::vector<double> y = {z, 0.0, z + x0, 0.0};
  ASSERT_EQ(integrator.Reinitialize(0.0, y), IntegratorStatus::kOk);
  const double omega = plant.cantilever().angular_frequency();
  const double u = z + plant.CalcPhysicalForce(false, false, z, 0.0).force / 0.2;
  double max_error = 0.0;
  for (int i = 1; i <= 100; ++i) {
    double t = 0.0;
    IntegratorStatus status = IntegratorStatus::kRootFound;
    // The plant's deflection-minimum root (g4) stops once per swing; those stops change nothing here.
    while (status == IntegratorStatus::kRootFound) status = integrator.Advance(i * 2e-5, false, y, &t);
    ASSERT_EQ(status, IntegratorStatus::kOk) << integrator.summary().message();
    const auto exact = actuators::CalcDampedOscillatorResponse(omega, 1.0 / (2 * q), z + x0, 0.0, u, t);
    max_error = std::max(max_error, std::abs(y[2] - exact.position));
  }
  const double bound = static_cast<double>(integrator.summary().num_steps) * (1e-10 * (z + x0) + 1e-15) + 1e-15;
  std::printf("Q = %g: max |Δz| = %.3g m (bound %.3g m), %ld steps\n", q, max_error, bound,
              integrator.summary().num_steps);
  EXPECT_LT(max_error, bound);
}

INSTANTIATE_TEST_SUITE_P(QualityFactors, FreeCantileverTest, ::testing::Values(10.0, 100.0, 1000.0));

// The dynamic slave at rest in contact stays at the quasi-static equilibrium (the reset state).
TEST(SlavePlantTest, DynamicSlaveRestsAtEquilibrium) {
  DynamicSlave slave(testing::Slave(0.1, false));
  SlaveOutput out;
  ASSERT_EQ(slave.Reset(-2e-9, false, &out), SlaveStatus::kOk);
  const double gap0 = out.state.gap;
  EXPECT_TRUE(out.state.in_contact);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(slave.Advance(-2e-9, 1e-5, &out), SlaveStatus::kOk);
  EXPECT_NEAR(out.state.gap, gap0, 1e-14);
  EXPECT_NEAR(out.state.cantilever_force, out.state.tip_sample_force, 1e-15);
  EXPECT_EQ(slave.Advance(std::nan(""), 1e-5, &out), SlaveStatus::kInvalidInput);
}

}  // namespace
}  // namespace nanoteleop::simulation
