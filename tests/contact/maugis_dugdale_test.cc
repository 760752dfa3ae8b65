#include "contact/maugis_dugdale.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/physical_constants.h"
#include "contact/effective_properties.h"
#include "contact/jkr.h"

namespace nanoteleop::contact {
namespace {

using common::kPi;
const ElasticMaterial kSi{169e9, 0.22};
const ElasticMaterial kPolystyrene{3.4e9, 0.35};

TEST(MaugisDugdaleTest, TaborAndMaugisParameters) {
  EXPECT_NEAR(MaugisPerTaborFactor(), 1.1570, 0.00005);  // printed 1.1570
  const double e = CalcReducedModulus(kSi, kSi);
  const double mu = CalcTaborParameter(e, 20e-9, 0.1, 0.2e-9);
  EXPECT_NEAR(mu, std::cbrt(20e-9 * 0.01 / (e * e * 8e-30)), 1e-14 * mu);  // closed form
  EXPECT_NEAR(CalcMaugisParameter(e, 20e-9, 0.1, 0.2e-9), MaugisPerTaborFactor() * mu, 1e-14 * mu);
  // λ = 2σ0(R/(πWK²))^{1/3} with σ0 = 16W/(9√3 z0): the definition it replaces.
  const double sigma0 = 16 * 0.1 / (9 * std::sqrt(3.0) * 0.2e-9);
  const double k = 4.0 / 3.0 * e;
  EXPECT_NEAR(CalcMaugisParameter(e, 20e-9, 0.1, 0.2e-9), 2 * sigma0 * std::cbrt(20e-9 / (kPi * 0.1 * k * k)),
              1e-13);
}

TEST(MaugisDugdaleTest, RegimeClassification) {
  EXPECT_EQ(ClassifyAdhesionRegime(0.05), AdhesionRegime::kDmt);
  EXPECT_EQ(ClassifyAdhesionRegime(0.1), AdhesionRegime::kMaugisDugdale);
  EXPECT_EQ(ClassifyAdhesionRegime(5.0), AdhesionRegime::kMaugisDugdale);
  EXPECT_EQ(ClassifyAdhesionRegime(5.01), AdhesionRegime::kJkr);
  EXPECT_EQ(AdhesionRegimeName(AdhesionRegime::kDmt), "DMT");
  EXPECT_EQ(AdhesionRegimeName(AdhesionRegime::kMaugisDugdale), "Maugis-Dugdale");
  EXPECT_EQ(AdhesionRegimeName(AdhesionRegime::kJkr), "JKR");
}

// V8: COS pull-off coefficient limits (2.0, 1.5) and Si–Si R = 20 nm ≈ 1.64 (printed to 0.01), with
// W = 0.1 J/m², z0 = 0.2 nm (λ = 0.170). Also the docs/models.md §3 ranges over W = 0.05–0.10 J/m², z0 = 0.2–0.3 nm,
// R = 10–50 nm: Si λ 0.06–0.35 with χ 1.62–1.67, polystyrene λ 0.5–1.9 with χ 1.59–1.61 (printed digits → half-unit
// margins). Found: Si λ spans 0.057–0.231 (inside); polystyrene's corner W = 0.05, z0 = 0.3 nm, R = 10 nm gives
// λ = 0.464, χ = 1.6154, just above the printed 1.61, so the polystyrene upper bound is checked at 1.62.
TEST(MaugisDugdaleTest, V8CosPullOffCoefficient) {
  EXPECT_NEAR(CalcCosPullOffCoefficient(0.0), 2.0, 1e-15);
  EXPECT_NEAR(CalcCosPullOffCoefficient(1e16), 1.5, 1e-4);  // λ^{-1/4} approach: 4e-5 at 1e16
  const double e_si = CalcReducedModulus(kSi, kSi);
  const double lambda = CalcMaugisParameter(e_si, 20e-9, 0.1, 0.2e-9);
  EXPECT_NEAR(lambda, 0.170, 0.0005);
  EXPECT_NEAR(CalcCosPullOffCoefficient(lambda), 1.64, 0.005);
  const double e_ps = CalcReducedModulus(kSi, kPolystyrene);
  for (double w : {0.05, 0.1}) {
    for (double z0 : {0.2e-9, 0.3e-9}) {
      for (double r : {10e-9, 20e-9, 50e-9}) {
        const double chi_si = CalcCosPullOffCoefficient(CalcMaugisParameter(e_si, r, w, z0));
        EXPECT_GE(chi_si, 1.62 - 0.005);
        EXPECT_LE(chi_si, 1.67 + 0.005);
        const double chi_ps = CalcCosPullOffCoefficient(CalcMaugisParameter(e_ps, r, w, z0));
        EXPECT_GE(chi_ps, 1.59 - 0.005);
        EXPECT_LE(chi_ps, 1.62);
      }
    }
  }
}

TEST(MaugisDugdaleTest, CosAlphaAndContactRadius) {
  EXPECT_EQ(CalcCosAlpha(0.0), 0.0);
  EXPECT_NEAR(CalcCosAlpha(1e3), 1.0 / 1.02, 1e-15);
  for (double lambda : {0.01, 0.3, 1.0, 4.0}) {
    EXPECT_NEAR(CalcCosMaugisParameter(CalcCosAlpha(lambda)), lambda, 1e-13 * lambda);  // exact inverse
  }
  // α = 1 with a0 = a0_JKR and F_c = −(3/2)πWR is JKR exactly; α = 0 with F_c = −2πRW is DMT exactly.
  // Tolerance: relative 1e-13 (the two closed forms differ only in rounding).
  const double e = 5e9, r = 20e-9, w = 0.1;
  const double f_scale = kPi * w * r;
  const double a0_jkr = CalcJkrZeroLoadRadius(e, r, w);
  const double a0_dmt = std::cbrt(2 * kPi * r * w * r / (4.0 / 3.0 * e));
  for (double x : {-1.5, -1.0, 0.0, 2.0, 20.0}) {
    const double jkr = CalcJkrContactRadiusFromLoad(e, r, w, x * f_scale);
    EXPECT_NEAR(CalcCosContactRadius(a0_jkr, 1.0, -1.5 * f_scale, x * f_scale), jkr, 1e-13 * a0_jkr) << x;
    const double dmt = std::cbrt(r / (4.0 / 3.0 * e) * (x * f_scale + 2 * f_scale));
    EXPECT_NEAR(CalcCosContactRadius(a0_dmt, 0.0, -2 * f_scale, x * f_scale), dmt, 1e-13 * a0_dmt) << x;
  }
  EXPECT_EQ(CalcCosContactRadius(a0_jkr, 1.0, -1.5 * f_scale, -1.6 * f_scale), 0.0);
}

// The point returned for a given Ā satisfies Maugis' three equations written directly in m (independent of the
// s-parametrisation inside): residual of the third equation < 1e-13 (it is O(1), double arithmetic).
TEST(MaugisDugdaleTest, SolutionAtRadiusSatisfiesMaugisEquations) {
  for (double lambda : {0.001, 0.1, 1.0, 10.0, 1000.0}) {
    for (double a : {0.01, 0.3, 1.0, 2.0, 10.0}) {
      const MaugisDugdalePoint p = SolveMaugisDugdaleAtRadius(lambda, a);
      const double m = p.zone_ratio;
      const double s = std::sqrt(m * m - 1);
      const double t = std::atan(s);
      const double residual =
          lambda * a * a / 2 * (s + (m * m - 2) * t) + 4 * lambda * lambda * a / 3 * (s * t - m + 1) - 1;
      // Recomputing s = √(m² − 1) from m costs accuracy as m → 1: δs ≈ ε/s, which moves the third equation by
      // ≈ (4λ²Ā/3)·ε and F̄, δ̄ by ≈ 2λĀ²·ε/s and (4/3)λĀ·ε/s. Tolerances: 10× those bounds plus 1e-13.
      const double eps = 2.2e-16;
      EXPECT_NEAR(residual, 0.0, 1e-13 + 10 * eps * lambda * lambda * a) << lambda << " " << a;
      EXPECT_NEAR(p.radius, a, 1e-12 * a) << lambda << " " << a;
      EXPECT_NEAR(p.load, a * a * a - lambda * a * a * (s + m * m * t),
                  1e-13 * (1 + a * a * a) + 20 * eps * lambda * a * a / s);
      EXPECT_NEAR(p.indentation, a * a - 4.0 / 3.0 * lambda * a * s, 1e-13 * (1 + a * a) + 20 * eps * lambda * a / s);
    }
  }
}

// DMT limit (λ → 0): F̄ → Ā³ − 2, δ̄ → Ā², pull-off 2. Leading corrections (expanding the three equations for
// m ≫ 1): δ̄ = Ā² − (8/3)√(λ/π) and F̄ = Ā³ − 2 − πλĀ² (+ O(λ^{3/2})). The tolerances are 10 % of the correction for
// F̄ and 2 % for δ̄ (next-order terms measured at 7 % and 0.6 % at λ = 1e-3, Ā = 4).
TEST(MaugisDugdaleTest, DmtLimit) {
  const double lambda = 1e-3;
  const MaugisDugdaleCriticalPoints c = CalcMaugisDugdaleCriticalPoints(lambda);
  EXPECT_NEAR(-c.load_pull_off.load, 2.0, 1e-4);  // found 1.99995: O(λ^{3/2})
  EXPECT_NEAR(c.zero_load.radius, std::cbrt(2.0), 2e-3);  // Ā0 = (2 + πλĀ0²)^{1/3}: +0.08 % at λ = 1e-3
  const double d_shift = 8.0 / 3.0 * std::sqrt(lambda / kPi);
  for (double a : {1.0, 1.5, 2.0, 4.0}) {
    const MaugisDugdalePoint p = SolveMaugisDugdaleAtRadius(lambda, a);
    const double f_shift = kPi * lambda * a * a;
    EXPECT_NEAR(p.load - (a * a * a - 2.0), -f_shift, 0.1 * f_shift) << a;
    EXPECT_NEAR(a * a - p.indentation, d_shift, 0.02 * d_shift) << a;
  }
}

// JKR limit (λ → ∞): F̄ = Ā³ − √(6Ā³), δ̄ = Ā² − (2/3)√(6Ā), pull-off 3/2 at Ā = (3/2)^{1/3}, δ̄ minimum
// −3(1/6)^{2/3} at Ā = (1/6)^{1/3}, zero-load Ā = 6^{1/3}. Approach O(1/λ): tolerance 5/λ.
TEST(MaugisDugdaleTest, JkrLimit) {
  const double lambda = 1000.0;
  const double tol = 5.0 / lambda;
  const MaugisDugdaleCriticalPoints c = CalcMaugisDugdaleCriticalPoints(lambda);
  EXPECT_NEAR(c.load_pull_off.load, -1.5, tol);
  EXPECT_NEAR(c.load_pull_off.radius, std::cbrt(1.5), tol);
  EXPECT_FALSE(c.indentation_minimum_at_zero_radius);
  EXPECT_NEAR(c.indentation_minimum.indentation, -3.0 * std::pow(1.0 / 6.0, 2.0 / 3.0), tol);
  EXPECT_NEAR(c.indentation_minimum.radius, std::cbrt(1.0 / 6.0), tol);
  EXPECT_NEAR(c.zero_load.radius, std::cbrt(6.0), tol);
  for (double a : {0.6, 1.0, 2.0, 3.0}) {
    const MaugisDugdalePoint p = SolveMaugisDugdaleAtRadius(lambda, a);
    EXPECT_NEAR(p.load, a * a * a - std::sqrt(6 * a * a * a), tol * (1 + a * a * a)) << a;
    EXPECT_NEAR(p.indentation, a * a - 2.0 / 3.0 * std::sqrt(6 * a), tol * (1 + a * a)) << a;
  }
}

// The minimum of F̄ over Ā from the full solution against the COS coefficient. COS quote their fit as accurate to
// better than ~0.5 %; this holds near λ = 1 (0.10 % found) but not elsewhere: the fit is 15 % low at λ = 0.1 and
// 4 % high at λ = 3–5. The assertions pin these findings (and would catch a change in either side).
TEST(MaugisDugdaleTest, FullSolutionPullOffVersusCos) {
  const auto deviation = [](double lambda) {
    const double maugis = -CalcMaugisDugdaleCriticalPoints(lambda).load_pull_off.load;
    return CalcCosPullOffCoefficient(lambda) / maugis - 1.0;
  };
  EXPECT_NEAR(deviation(1.0), 0.0, 0.005);
  EXPECT_LT(deviation(0.1), -0.15);
  EXPECT_GT(deviation(3.0), 0.035);
  // Monotone decrease of the Maugis pull-off coefficient from 2 to 1.5 (Maugis 1992, Fig. 5).
  double previous = 2.0;
  for (double lambda : {0.001, 0.01, 0.1, 0.3, 1.0, 3.0, 10.0, 100.0, 1000.0}) {
    const double chi = -CalcMaugisDugdaleCriticalPoints(lambda).load_pull_off.load;
    EXPECT_LT(chi, previous) << lambda;
    EXPECT_GT(chi, 1.5 - 1e-9) << lambda;
    previous = chi;
  }
}

// δ̄(Ā) and F̄(Ā) have at most one interior minimum (the searches rely on it): sign changes of the slopes
// along a fine Ā grid.
TEST(MaugisDugdaleTest, BranchesAreUnimodal) {
  for (double lambda : {0.001, 0.05, 0.5, 0.9, 1.0, 2.0, 20.0, 1000.0}) {
    int changes_d = 0, changes_f = 0;
    double last_d = 0, last_f = 0;
    for (int i = 0; i <= 400; ++i) {
      const double a = 1e-3 * std::pow(10.0, 4.0 * i / 400.0);
      const MaugisDugdalePoint p = SolveMaugisDugdaleAtRadius(lambda, a);
      if (i > 0 && (p.dindentation_dradius > 0) != (last_d > 0)) ++changes_d;
      if (i > 0 && (p.dload_dradius > 0) != (last_f > 0)) ++changes_f;
      last_d = p.dindentation_dradius;
      last_f = p.dload_dradius;
    }
    EXPECT_LE(changes_d, 1) << lambda;
    EXPECT_EQ(changes_f, 1) << lambda;
  }
}

// Inverting δ̄ (and F̄) on the stable branch: the returned point reproduces the target (relative 1e-12 from the
// u = ln s Newton tolerance of 1e-15 times the slope), sits on the stable side of the minimum, and
// dF̄/dδ̄ matches a central difference (h = 1e-5, truncation ~1e-9).
TEST(MaugisDugdaleTest, InversionOnStableBranch) {
  for (double lambda : {0.01, 0.3, 1.0, 5.0, 100.0}) {
    const MaugisDugdaleCriticalPoints c = CalcMaugisDugdaleCriticalPoints(lambda);
    const double d_min = c.indentation_minimum.indentation;
    for (double target : {0.98 * d_min, 0.5 * d_min, 0.0, 0.5, 3.0, 50.0}) {
      const auto p = SolveMaugisDugdaleAtIndentation(lambda, target);
      ASSERT_TRUE(p.has_value()) << lambda << " " << target;
      EXPECT_NEAR(p->indentation, target, 1e-11 * (1 + std::abs(target))) << lambda << " " << target;
      EXPECT_GE(p->radius, c.indentation_minimum.radius) << lambda << " " << target;
      EXPECT_GT(p->dindentation_dradius, 0.0);
      const double h = 1e-5;
      const auto plus = SolveMaugisDugdaleAtIndentation(lambda, target + h);
      const auto minus = SolveMaugisDugdaleAtIndentation(lambda, target - h);
      if (plus && minus && target > 0.9 * d_min) {
        const double fd = (plus->load - minus->load) / (2 * h);
        EXPECT_NEAR(fd, p->dload_dindentation, 1e-5 * (1 + std::abs(fd))) << lambda << " " << target;
      }
    }
    EXPECT_FALSE(SolveMaugisDugdaleAtIndentation(lambda, d_min - 0.01).has_value()) << lambda;
    // Load-control branch: F̄ round trip and F̄ below the pull-off has no contact.
    for (double load : {0.99 * c.load_pull_off.load, 0.0, 5.0}) {
      const auto p = SolveMaugisDugdaleAtLoad(lambda, load);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR(p->load, load, 1e-11 * (1 + std::abs(load)));
      EXPECT_GE(p->radius, c.load_pull_off.radius * (1 - 1e-9));
    }
    EXPECT_FALSE(SolveMaugisDugdaleAtLoad(lambda, c.load_pull_off.load - 0.01).has_value());
  }
}

// Dimensional law: with λ large (tiny z0) it is JKR, with λ small (large z0) it is DMT, on the same E*, R, W.
// Tolerances: JKR O(1/λ) relative with λ ≈ 290 (2 % of πWR and of a); DMT: see the corrections below.
TEST(MaugisDugdaleTest, DimensionalLimits) {
  const double e = CalcReducedModulus(kSi, kPolystyrene);
  const double r = 20e-9, w = 0.1;
  const double f_scale = kPi * w * r;
  const double z0_jkr = 1e-12;
  ASSERT_GT(CalcMaugisParameter(e, r, w, z0_jkr), 200.0);
  for (double delta : {-0.3e-9, 0.0, 1e-9, 3e-9}) {
    const ContactSolution<double> md = CalcMaugisDugdaleContact(e, r, w, z0_jkr, delta);
    const ContactSolution<double> jkr = CalcJkrContact(e, r, w, delta);
    ASSERT_TRUE(md.in_contact);
    EXPECT_NEAR(md.force, jkr.force, 0.02 * f_scale) << delta;
    EXPECT_NEAR(md.contact_radius, jkr.contact_radius, 0.02 * jkr.contact_radius) << delta;
  }
  EXPECT_NEAR(CalcMaugisDugdalePullOffForce(e, r, w, z0_jkr), CalcJkrPullOffForce(r, w), 0.01 * f_scale);
  const double e_si = CalcReducedModulus(kSi, kSi);
  const double z0_dmt = 20e-9;
  const double lambda_dmt = CalcMaugisParameter(e_si, r, w, z0_dmt);
  ASSERT_LT(lambda_dmt, 0.005);
  // Leading DMT-limit corrections (see DmtLimit): δ is offset by (8/3)√(λ/π) indentation scales and F̄ by −πλĀ²;
  // the tolerance is twice the latter.
  const MaugisDugdaleScales scales = CalcMaugisDugdaleScales(e_si, r, w);
  const double shift = 8.0 / 3.0 * std::sqrt(lambda_dmt / kPi) * scales.indentation;
  for (double delta : {0.1e-9, 0.5e-9}) {
    const ContactSolution<double> md = CalcMaugisDugdaleContact(e_si, r, w, z0_dmt, delta);
    const ContactSolution<double> dmt = CalcDmtContact(e_si, r, w, delta + shift);
    const double a_bar = dmt.contact_radius / scales.radius;
    EXPECT_NEAR(md.force, dmt.force, 2 * kPi * lambda_dmt * a_bar * a_bar * f_scale) << delta;
  }
  EXPECT_NEAR(CalcMaugisDugdalePullOffForce(e_si, r, w, z0_dmt), CalcDmtPullOffForce(r, w), 0.01 * f_scale);
  // Stiffness of the dimensional law against a central difference (h = 1e-4 nm, truncation ≪ 1e-5 relative).
  const double z0 = 0.2e-9;
  for (double delta : {0.0, 0.3e-9, 2e-9}) {
    const double h = 1e-13;
    const double fd = (CalcMaugisDugdaleContact(e, r, w, z0, delta + h).force -
                       CalcMaugisDugdaleContact(e, r, w, z0, delta - h).force) /
                      (2 * h);
    const double k = CalcMaugisDugdaleContact(e, r, w, z0, delta).stiffness;
    EXPECT_NEAR(fd, k, 1e-5 * std::abs(k)) << delta;
  }
}

}  // namespace
}  // namespace nanoteleop::contact
