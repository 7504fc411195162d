// Packing of the K-means tracker state into a fixed-length vector (layout in the header).
#include "estimation/kmeans/kmeans_state.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace saccade::estimation::kmeans {

void KMeansTrackerState::pack(Eigen::Ref<Eigen::VectorXd> out) const {
  if (out.size() != kPackedSize) {
    throw std::invalid_argument("KMeansTrackerState::pack: output size " +
                                std::to_string(out.size()) + ", expected " +
                                std::to_string(kPackedSize));
  }
  out[0] = n_target;
  out[1] = m_non_target;
  out[2] = ellipse.centre.x();
  out[3] = ellipse.centre.y();
  out[4] = ellipse.covariance(0, 0);
  out[5] = ellipse.covariance(0, 1);
  out[6] = ellipse.covariance(1, 1);
  out[7] = target_pixels;
  out[8] = ellipse_pixels;
  out[9] = reliability;
  int k = 10;
  for (const Feature& f : target) {
    out.segment<5>(k) = f;
    k += 5;
  }
  for (const Feature& f : non_target) {
    out.segment<5>(k) = f;
    k += 5;
  }
  out[k++] = m_interior;
  for (const Feature& f : interior) {
    out.segment<5>(k) = f;
    k += 5;
  }
}

Eigen::VectorXd KMeansTrackerState::pack() const {
  Eigen::VectorXd v(kPackedSize);
  pack(v);
  return v;
}

KMeansTrackerState KMeansTrackerState::unpack(const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (v.size() != kPackedSize) {
    throw std::invalid_argument("KMeansTrackerState::unpack: input size " +
                                std::to_string(v.size()) + ", expected " +
                                std::to_string(kPackedSize));
  }
  KMeansTrackerState s;
  s.n_target = static_cast<int>(std::lround(v[0]));
  s.m_non_target = static_cast<int>(std::lround(v[1]));
  if (s.n_target < 0 || s.n_target > kMaxTargetCentres) {
    throw std::invalid_argument("KMeansTrackerState::unpack: n_target out of range");
  }
  if (s.m_non_target < 0 || s.m_non_target > kMaxNonTargetCentres) {
    throw std::invalid_argument("KMeansTrackerState::unpack: m_non_target out of range");
  }
  s.ellipse.centre = Eigen::Vector2d(v[2], v[3]);
  s.ellipse.covariance << v[4], v[5], v[5], v[6];
  s.target_pixels = static_cast<int>(std::lround(v[7]));
  s.ellipse_pixels = static_cast<int>(std::lround(v[8]));
  s.reliability = v[9];
  int k = 10;
  for (Feature& f : s.target) {
    f = v.segment<5>(k);
    k += 5;
  }
  for (Feature& f : s.non_target) {
    f = v.segment<5>(k);
    k += 5;
  }
  s.m_interior = static_cast<int>(std::lround(v[k++]));
  if (s.m_interior < 0 || s.m_interior > kMaxInteriorCentres) {
    throw std::invalid_argument("KMeansTrackerState::unpack: m_interior out of range");
  }
  for (Feature& f : s.interior) {
    f = v.segment<5>(k);
    k += 5;
  }
  return s;
}

KMeansTrackerState shift_ellipse_centre(const KMeansTrackerState& state,
                                        const Eigen::Vector2d& shift) {
  KMeansTrackerState out = state;
  out.ellipse.centre += shift;
  return out;
}

}  // namespace saccade::estimation::kmeans
