#include "actuators/piezo_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::actuators {
namespace {

using common::kPi;

// docs/models.md §6 tube example (L 25.4 mm, D 6.35 mm, h 0.508 mm, 100 V). The table prints 2–3 significant digits:
// half a unit of the last printed digit (0.05 µm for Δx, 0.005 µm for Δz).
TEST(PiezoGeometryTest, TubeScannerExample) {
  PiezoTubeParams tube;  // PZT-5H defaults
  tube.ValidateOrThrow();
  EXPECT_NEAR(CalcTubeLateralDeflection(tube, 100.0) * 1e6, 4.9, 0.05);
  EXPECT_NEAR(CalcTubeAxialExtension(tube, 100.0) * 1e6, 1.37, 0.005);
  tube.d31 = kPzt4.d31;
  EXPECT_NEAR(CalcTubeLateralDeflection(tube, 100.0) * 1e6, 2.2, 0.05);
  // The exact value is 0.615 µm, printed as 0.62 (rounded half up): allow the half unit plus round-off.
  EXPECT_NEAR(CalcTubeAxialExtension(tube, 100.0) * 1e6, 0.62, 0.005 + 1e-12);
  // Recomputed from Chen's formulas to round-off; |d31| convention: the sign of d31 does not flip the motion,
  // the sign of V does.
  const double lateral = 2 * std::sqrt(2.0) * 123e-12 * 100 * 25.4e-3 * 25.4e-3 / (kPi * 6.35e-3 * 0.508e-3);
  EXPECT_NEAR(CalcTubeLateralDeflection(tube, 100.0), lateral, 1e-15 * lateral);
  tube.d31 = -tube.d31;
  EXPECT_NEAR(CalcTubeLateralDeflection(tube, 100.0), lateral, 1e-15 * lateral);
  EXPECT_NEAR(CalcTubeLateralDeflection(tube, -100.0), -lateral, 1e-15 * lateral);
  // Lateral/axial ratio 2√2·L/(π·D), independent of the material.
  EXPECT_NEAR(CalcTubeLateralDeflection(tube, 1.0) / CalcTubeAxialExtension(tube, 1.0),
              2 * std::sqrt(2.0) * 25.4 / (kPi * 6.35), 1e-14);
}

// Ceramics table, docs/models.md §6 (pm/V, exact as printed).
TEST(PiezoGeometryTest, CeramicsTable) {
  ASSERT_EQ(kPiezoCeramics.size(), 3u);
  EXPECT_EQ(kPiezoCeramics[0].name, "PZT-5H");
  EXPECT_DOUBLE_EQ(kPzt5H.d33, 593e-12);
  EXPECT_DOUBLE_EQ(kPzt5H.d31, -274e-12);
  EXPECT_DOUBLE_EQ(kPzt5A.d33, 374e-12);
  EXPECT_DOUBLE_EQ(kPzt5A.d31, -171e-12);
  EXPECT_DOUBLE_EQ(kPzt4.d33, 289e-12);
  EXPECT_DOUBLE_EQ(kPzt4.d31, -123e-12);
  for (const auto& c : kPiezoCeramics) {
    EXPECT_GT(c.d33, 0.0);
    EXPECT_LT(c.d31, 0.0);
  }
}

// Stack relations, recomputed by hand for the default stack: ΔL0 = 100·593 pm/V·100 V = 5.93 µm,
// k_p = 50 GPa·1e-4 m²/0.01 m = 5e8 N/m, F_b = 2965 N. Round-off tolerance 1e-14 relative.
TEST(PiezoGeometryTest, StackStrokeStiffnessAndLoads) {
  const PiezoStackParams stack;
  stack.ValidateOrThrow();
  EXPECT_NEAR(CalcStackFreeStroke(stack, 100.0), 5.93e-6, 1e-14 * 5.93e-6);
  EXPECT_NEAR(CalcStackStiffness(stack), 5e8, 1e-14 * 5e8);
  EXPECT_NEAR(CalcStackBlockedForce(stack, 100.0), 2965.0, 1e-12 * 2965.0);
  // Spring equal to the stack stiffness halves the stroke; a rigid one blocks it; a free one leaves ΔL0.
  EXPECT_NEAR(CalcStackStrokeAgainstSpring(stack, 100.0, 5e8), 0.5 * 5.93e-6, 1e-14 * 5.93e-6);
  EXPECT_NEAR(CalcStackStrokeAgainstSpring(stack, 100.0, 0.0), 5.93e-6, 1e-14 * 5.93e-6);
  EXPECT_NEAR(CalcStackStrokeAgainstSpring(stack, 100.0, 1e15), 5.93e-6 * 5e8 / (5e8 + 1e15), 1e-26);
  // Force balance in the spring case: k_s·ΔL = F_b − k_p·ΔL.
  const double ks = 2e8;
  const double dl = CalcStackStrokeAgainstSpring(stack, 100.0, ks);
  EXPECT_NEAR(ks * dl, CalcStackBlockedForce(stack, 100.0) - CalcStackStiffness(stack) * dl, 1e-12 * 2965.0);
  // Constant load: offset −F/k_p, stroke (difference between two voltages) unchanged; F = F_b gives zero extension.
  const double f = 1000.0;
  EXPECT_NEAR(CalcStackExtensionUnderLoad(stack, 0.0, f), -f / 5e8, 1e-14 * 2e-6);
  EXPECT_NEAR(CalcStackExtensionUnderLoad(stack, 100.0, f) - CalcStackExtensionUnderLoad(stack, 0.0, f), 5.93e-6,
              1e-14 * 5.93e-6);
  EXPECT_NEAR(CalcStackExtensionUnderLoad(stack, 100.0, CalcStackBlockedForce(stack, 100.0)), 0.0, 1e-20);
}

TEST(PiezoGeometryTest, Validation) {
  PiezoStackParams stack;
  stack.layer_count = 0;
  try {
    stack.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "piezo_stack.layer_count (0) must be >= 1");
  }
  stack = {};
  stack.area = -1.0;
  EXPECT_THROW(stack.ValidateOrThrow(), common::ValidationError);
  PiezoTubeParams tube;
  tube.wall_thickness = 4e-3;
  try {
    tube.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "piezo_tube.wall_thickness (4 mm) must be < diameter/2 (3.175 mm)");
  }
  tube = {};
  tube.d31 = 0.0;
  EXPECT_THROW(tube.ValidateOrThrow(), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::actuators
