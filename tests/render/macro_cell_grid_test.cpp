#include "superz/render/internal/macro_cell_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include "superz/render/classification.h"
#include "tests/support/analytic_volumes.h"

namespace superz {
namespace {

// A field with all three kinds of cell: a solid ball (uniform interior, ramped surface), a thin
// shell, faint haze below the threshold and empty space.
std::shared_ptr<ScalarVolume> MixedField() {
  return testing::Sampled(testing::Cube(40, 1.0, {0, 0, 0}), [](const Eigen::Vector3d& p) {
    const double ball = std::clamp(9.0 - (p - Eigen::Vector3d(14, 15, 16)).norm(), 0.0, 1.0);
    const double shell =
        std::clamp(1.0 - std::abs((p - Eigen::Vector3d(24, 22, 20)).norm() - 11), 0.0, 1.0);
    const double haze = p.z() > 34 ? 0.002 : 0.0;
    return std::max({ball, shell, haze});
  });
}

// Checks every claim the grid makes at index-space point q against the field itself.
void ExpectCellHolds(const MacroCellGrid& grid, const MaterialClassifier& cls, double threshold,
                     const Eigen::Vector3d& q) {
  Eigen::Vector3d low;
  const long cell = grid.Locate(q, low);
  if (cell < 0) return;
  for (int a = 0; a < 3; ++a) {
    ASSERT_GE(q[a], low[a] - 1e-9) << q.transpose();
    ASSERT_LT(q[a], low[a] + MacroCellGrid::kCell + 1e-9) << q.transpose();
  }
  const ScalarVolume& f = cls.field();
  const double alpha = cls.AlphaOfValue(f.SampleIndex(q));
  switch (grid.kind(cell)) {
    case CellKind::kEmpty:
      ASSERT_TRUE(!(alpha > 0.0) || alpha < threshold)
          << "visible sample in an empty cell at " << q.transpose() << ": " << alpha;
      break;
    case CellKind::kUniform:
      ASSERT_EQ(f.SampleIndex(q), grid.uniform_value(cell)) << q.transpose();
      ASSERT_EQ(f.GradientIndex(q), Eigen::Vector3d::Zero()) << q.transpose();
      break;
    case CellKind::kMixed:
      break;
  }
}

void ExpectGridHolds(const RenderMaterial& m, double threshold) {
  RenderSettings st;
  st.step = 0.5;
  const MaterialClassifier cls(m, st);
  const MacroCellGrid grid(cls, threshold);
  const Eigen::Vector3i n = cls.field().geometry().dims;
  EXPECT_GT(grid.CountOf(CellKind::kEmpty), 0u);
  EXPECT_GT(grid.CountOf(CellKind::kMixed), 0u);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int t = 0; t < 60000; ++t) {
    Eigen::Vector3d q;
    for (int a = 0; a < 3; ++a) q[a] = -1.0 + (n[a] + 1.0) * unit(rng);
    ExpectCellHolds(grid, cls, threshold, q);
    // On and just either side of a cell face, where rounding decides which cell a sample is in.
    const int axis = t % 3;
    const double face =
        std::round((q[axis] + 1.0) / MacroCellGrid::kCell) * MacroCellGrid::kCell - 1.0;
    for (const double eps : {-1e-12, 0.0, 1e-12}) {
      Eigen::Vector3d r = q;
      r[axis] = face + eps;
      ExpectCellHolds(grid, cls, threshold, r);
    }
  }
}

TEST(MacroCellGrid, LabelCellsClaimOnlyWhatTheirSamplesHold) {
  const RenderMaterial m = testing::Material("mixed", MixedField(), {1, 1, 1}, 0.6);
  ExpectGridHolds(m, 0.0);
  ExpectGridHolds(m, 0.005);  // the haze (α ≈ 0.0006 per step) is empty above alpha_min
  RenderSettings st;
  const MaterialClassifier cls(m, st);
  EXPECT_GT(MacroCellGrid(cls, 0.0).CountOf(CellKind::kUniform), 0u);  // the ball's interior
  EXPECT_GT(MacroCellGrid(cls, 0.005).CountOf(CellKind::kEmpty),
            MacroCellGrid(cls, 0.0).CountOf(CellKind::kEmpty));
}

TEST(MacroCellGrid, TransferCellsClaimOnlyWhatTheirSamplesHold) {
  // A band-pass transfer function over the same values: only 0.3-0.7 is visible, so the ball's
  // interior (1) and the background (0) are empty, and the outside value counts at the faces.
  RenderMaterial m = testing::Material("band", MixedField(), {1, 1, 1}, 1.0);
  m.transfer.points = {{0.25f, 0.0f}, {0.3f, 0.8f}, {0.7f, 0.8f}, {0.75f, 0.0f}};
  ExpectGridHolds(m, 0.0);
  RenderMaterial outside = m;
  outside.field = std::make_shared<ScalarVolume>(m.field->geometry(), m.field->values(), 0.5f);
  ExpectGridHolds(outside, 0.0);
}

}  // namespace
}  // namespace superz
