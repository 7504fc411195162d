// Tests of the tracker state's fixed-length packing and of the external ellipse-centre shift.
#include "estimation/kmeans/kmeans_state.hpp"

#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>

#include <gtest/gtest.h>

namespace saccade::estimation::kmeans {
namespace {

KMeansTrackerState sample_state() {
  KMeansTrackerState s;
  s.n_target = 3;
  s.m_non_target = 16;
  for (int i = 0; i < kMaxTargetCentres; ++i) {
    s.target[static_cast<std::size_t>(i)] << 10.0 * i, 1.0 + i, 2.0 + i, 300.5 + i, 200.25 - i;
  }
  for (int j = 0; j < kMaxNonTargetCentres; ++j) {
    s.non_target[static_cast<std::size_t>(j)] << 5.0 * j, 3.0, -j, 100.0 + j, 50.0 + 2.0 * j;
  }
  s.m_interior = 5;
  for (int j = 0; j < kMaxInteriorCentres; ++j) {
    s.interior[static_cast<std::size_t>(j)] << 7.0 * j, -1.0, j, 310.0 - j, 60.5 + j;
  }
  s.ellipse.centre = Eigen::Vector2d(321.25, 239.75);
  s.ellipse.covariance << 130.0, -12.5, -12.5, 75.0;
  s.target_pixels = 1200;
  s.ellipse_pixels = 5025;
  s.reliability = 0.8125;
  return s;
}

TEST(KMeansTrackerState, PackedSizeIsFixed) {
  EXPECT_EQ(KMeansTrackerState::kPackedSize, 10 + 5 * 8 + 5 * 64 + 1 + 5 * 16);
  EXPECT_EQ(KMeansTrackerState{}.pack().size(), KMeansTrackerState::kPackedSize);
}

// A state built where memory held other bits packs to the same vector as one built anywhere:
// the unused centre slots are zeros, not whatever the storage held (two runs of one config
// must carry the same discrete state, issue 11).
TEST(KMeansTrackerState, DefaultStatePacksToTheSameVectorWhateverTheStorageHeld) {
  alignas(KMeansTrackerState) unsigned char storage[sizeof(KMeansTrackerState)];
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i + sizeof(double) <= sizeof storage; i += sizeof(double)) {
    std::memcpy(storage + i, &nan, sizeof(double));
  }
  const auto* state = new (storage) KMeansTrackerState;
  const Eigen::VectorXd v = state->pack();
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(KMeansTrackerState::kPackedSize);
  expected[4] = 1.0;  // Sigma = I
  expected[6] = 1.0;
  EXPECT_EQ(v, expected);
  state->~KMeansTrackerState();
}

TEST(KMeansTrackerState, PackUnpackRoundTrip) {
  const KMeansTrackerState s = sample_state();
  const Eigen::VectorXd v = s.pack();
  EXPECT_EQ(v[0], 3.0);
  EXPECT_EQ(v[2], 321.25);
  EXPECT_EQ(v[5], -12.5);
  EXPECT_EQ(v[9], 0.8125);
  const KMeansTrackerState u = KMeansTrackerState::unpack(v);
  EXPECT_EQ(u.n_target, s.n_target);
  EXPECT_EQ(u.m_non_target, s.m_non_target);
  EXPECT_EQ(u.ellipse.centre, s.ellipse.centre);
  EXPECT_EQ(u.ellipse.covariance, s.ellipse.covariance);
  EXPECT_EQ(u.target_pixels, s.target_pixels);
  EXPECT_EQ(u.ellipse_pixels, s.ellipse_pixels);
  EXPECT_EQ(u.reliability, s.reliability);
  for (std::size_t i = 0; i < s.target.size(); ++i) {
    EXPECT_EQ(u.target[i], s.target[i]);
  }
  for (std::size_t j = 0; j < s.non_target.size(); ++j) {
    EXPECT_EQ(u.non_target[j], s.non_target[j]);
  }
  EXPECT_EQ(u.m_interior, 5);
  for (std::size_t j = 0; j < s.interior.size(); ++j) {
    EXPECT_EQ(u.interior[j], s.interior[j]);
  }
}

TEST(KMeansTrackerState, PackIntoPreSizedVectorAndRejectWrongSizes) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(KMeansTrackerState::kPackedSize);
  sample_state().pack(v);
  EXPECT_EQ(v[7], 1200.0);
  Eigen::VectorXd wrong(5);
  EXPECT_THROW(sample_state().pack(wrong), std::invalid_argument);
  EXPECT_THROW((void)KMeansTrackerState::unpack(wrong), std::invalid_argument);
  v[0] = kMaxTargetCentres + 1;
  EXPECT_THROW((void)KMeansTrackerState::unpack(v), std::invalid_argument);
  sample_state().pack(v);
  v[10 + 5 * kMaxTargetCentres + 5 * kMaxNonTargetCentres] = kMaxInteriorCentres + 1;  // m_interior
  EXPECT_THROW((void)KMeansTrackerState::unpack(v), std::invalid_argument);
}

TEST(KMeansTrackerState, ShiftMovesOnlyTheEllipseCentre) {
  const KMeansTrackerState s = sample_state();
  const KMeansTrackerState t = shift_ellipse_centre(s, Eigen::Vector2d(0.0, -4.5));
  EXPECT_EQ(t.ellipse.centre, Eigen::Vector2d(321.25, 235.25));
  EXPECT_EQ(t.ellipse.covariance, s.ellipse.covariance);
  EXPECT_EQ(t.target[0], s.target[0]);
  EXPECT_EQ(t.reliability, s.reliability);
}

}  // namespace
}  // namespace saccade::estimation::kmeans
