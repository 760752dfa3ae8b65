#include "scaling/scale_factors.h"

#include <gtest/gtest.h>

#include "common/validation.h"

namespace nanoteleop::scaling {
namespace {

TEST(ScaleFactorsTest, EsrfFactorsGiveV15AndV16) {
  ScaleFactors esrf;
  esrf.slave_meters_per_master_meter.setConstant(1e-6);
  esrf.master_newtons_per_tip_newton.setConstant(1e8);
  // V16 (docs/models.md §11): 1 mm at the master is 1 nm at the tip; 1 nN is felt as 100 mN. Products of decimal
  // powers: a few ulps.
  EXPECT_NEAR(esrf.slave_meters_per_master_meter.z() * 1e-3, 1e-9, 1e-24);
  EXPECT_NEAR(esrf.master_newtons_per_tip_newton.z() * 1e-9, 0.1, 1e-16);
  // V15: impedance ×100, power ×1e14.
  EXPECT_NEAR(esrf.ImpedanceScale().z(), 100.0, 1e-12);
  EXPECT_NEAR(esrf.PowerScale().z(), 1e14, 1e-2);
}

TEST(ScaleFactorsTest, ValidationNamesTheAxis) {
  ScaleFactors bad;
  bad.slave_meters_per_master_meter.z() = 0.0;
  try {
    bad.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "scaling.slave_meters_per_master_meter.z (0) must be > 0");
  }
  EXPECT_NO_THROW(ScaleFactors{}.ValidateOrThrow());
}

}  // namespace
}  // namespace nanoteleop::scaling
