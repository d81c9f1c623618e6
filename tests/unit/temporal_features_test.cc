#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/rng.h"
#include "engine/features/feature_view.h"
#include "engine/features/temporal_features.h"
#include "tests/unit/feature_reference.h"

namespace comot {
namespace {

SwarmFrame RandomFrame(size_t n, double extent, Rng& rng) {
  SwarmFrame f;
  f.Resize(n);
  for (size_t i = 0; i < n; ++i) {
    f.x[i] = rng.Uniform(-extent / 2, extent);  // any coordinate frame, not just [0, W]
    f.y[i] = rng.Uniform(0, extent);
    f.vx[i] = rng.Normal();
    f.vy[i] = rng.Normal();
  }
  return f;
}

void ExpectMatchesReference(const SwarmFrame& frame, const NeighbourRadii& radii) {
  FeatureExtractor extractor;
  std::vector<double> got;
  extractor.Compute(frame, radii, &got);
  const std::vector<double> want = testing::ReferenceFeatures(frame, radii);
  ASSERT_EQ(got.size(), want.size());
  for (size_t k = 0; k < got.size(); ++k) {
    const int feature = static_cast<int>(k % kRawFeatureCount);
    if (feature == kNAC || feature == kNS) {
      ASSERT_EQ(got[k], want[k]) << "agent " << k / kRawFeatureCount << " " << kRawFeatureNames[feature];
    } else {
      ASSERT_NEAR(got[k], want[k], 1e-9 * (1.0 + std::fabs(want[k])))
          << "agent " << k / kRawFeatureCount << " " << kRawFeatureNames[feature];
    }
  }
}

TEST(TemporalFeatures, EqualBruteForceOnRandomSwarms) {
  Rng rng(42);
  const NeighbourRadii cases[] = {{25, 100, 100}, {5, 20, 500}, {100, 500, 20}, {60, 60, 60}};
  for (const NeighbourRadii& radii : cases) {
    for (size_t n : {1u, 2u, 7u, 200u, 1000u}) {
      ExpectMatchesReference(RandomFrame(n, 1000.0, rng), radii);
    }
  }
}

TEST(TemporalFeatures, EqualBruteForceOnDenseAndCoincidentAgents) {
  Rng rng(7);
  SwarmFrame dense = RandomFrame(300, 40.0, rng);
  // Agents on top of each other are neighbours of each other (distance 0 ≤ radius).
  dense.x[1] = dense.x[0];
  dense.y[1] = dense.y[0];
  ExpectMatchesReference(dense, {25, 100, 100});
}

TEST(TemporalFeatures, RecognitionViewIsInvariantToRotationAndTranslation) {
  Rng rng(9);
  const SwarmFrame frame = RandomFrame(150, 300.0, rng);
  SwarmFrame moved = frame;
  const double c = std::cos(0.7), s = std::sin(0.7);
  for (size_t i = 0; i < frame.size(); ++i) {
    moved.x[i] = c * frame.x[i] - s * frame.y[i] + 1234.0;
    moved.y[i] = s * frame.x[i] + c * frame.y[i] - 77.0;
    moved.vx[i] = c * frame.vx[i] - s * frame.vy[i];
    moved.vy[i] = s * frame.vx[i] + c * frame.vy[i];
  }
  FeatureExtractor extractor;
  std::vector<double> a, b;
  extractor.Compute(frame, {30, 80, 60}, &a);
  extractor.Compute(moved, {30, 80, 60}, &b);
  for (size_t i = 0; i < frame.size(); ++i) {
    double va[kRecognitionFeatureCount], vb[kRecognitionFeatureCount];
    ProjectRow(FeatureView::kRecognition, &a[i * kRawFeatureCount], va);
    ProjectRow(FeatureView::kRecognition, &b[i * kRawFeatureCount], vb);
    for (int k = 0; k < kRecognitionFeatureCount; ++k) EXPECT_NEAR(va[k], vb[k], 1e-6) << i << " " << k;
  }
}

TEST(FeatureView, ProjectsTheDocumentedQuantities) {
  double raw[kRawFeatureCount] = {};
  raw[kVx] = 3;
  raw[kVy] = 4;
  raw[kAx] = 0;
  raw[kAy] = 2;
  raw[kSx] = 6;
  raw[kSy] = 8;
  raw[kCx] = -5;
  raw[kCy] = 12;
  raw[kNAC] = 9;
  raw[kNS] = 2;
  double view[kRecognitionFeatureCount];
  ProjectRow(FeatureView::kRecognition, raw, view);
  EXPECT_DOUBLE_EQ(view[0], 5.0);
  EXPECT_DOUBLE_EQ(view[1], 2.0);
  EXPECT_DOUBLE_EQ(view[2], 0.8);
  EXPECT_DOUBLE_EQ(view[3], 10.0);
  EXPECT_DOUBLE_EQ(view[4], 13.0);
  EXPECT_DOUBLE_EQ(view[5], 9.0);
  EXPECT_DOUBLE_EQ(view[6], 2.0);
  EXPECT_DOUBLE_EQ(view[7], 0.4);                          // |A| / speed
  EXPECT_DOUBLE_EQ(view[8], 2.0 / 9.0);                    // nS / nAC
  EXPECT_DOUBLE_EQ(view[9], (3 * -5 + 4 * 12) / 65.0);     // cos(v, C)
  EXPECT_DOUBLE_EQ(view[10], (3 * 6 + 4 * 8) / 50.0);      // cos(v, S)
  // No neighbours: cosines and ratios are defined as 0, not NaN.
  raw[kAx] = raw[kAy] = raw[kCx] = raw[kCy] = raw[kNAC] = 0;
  ProjectRow(FeatureView::kRecognition, raw, view);
  EXPECT_EQ(view[2], 0.0);
  EXPECT_EQ(view[8], 0.0);
  EXPECT_EQ(view[9], 0.0);
  // The DESIGN view is the first seven.
  double seven[7];
  ProjectRow(FeatureView::kRecognition7, raw, seven);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(seven[k], view[k]);
  EXPECT_EQ(ViewFeatureNames(FeatureView::kRecognition).size(), 11u);
  EXPECT_EQ(ViewFeatureNames(FeatureView::kRecognition7).size(), 7u);
  EXPECT_EQ(ViewFeatureNames(FeatureView::kRaw12).size(), 12u);
  EXPECT_EQ(ViewFromName("raw12"), FeatureView::kRaw12);
  EXPECT_EQ(ViewFromName("xyz"), std::nullopt);
}

}  // namespace
}  // namespace comot
