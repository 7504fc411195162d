// The K-means tracker's colour model against the head's true colours; see kmeans_colour_diagnosis.hpp.
#include "systems/oike2007/kmeans_colour_diagnosis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "estimation/kmeans/yuv.hpp"

namespace saccade::systems::oike2007 {

namespace {
double colour_distance(const Eigen::Vector3d& a, const estimation::kmeans::Feature& f, const Eigen::Vector3d& w) {
  const Eigen::Vector3d d = a - f.head<3>();
  return std::sqrt(w.dot(d.cwiseProduct(d)));
}

template <size_t N>
double nearest(const Eigen::Vector3d& c, const std::array<estimation::kmeans::Feature, N>& set, int count,
               const Eigen::Vector3d& w) {
  double best = std::numeric_limits<double>::infinity();
  for (int j = 0; j < count; ++j) best = std::min(best, colour_distance(c, set[static_cast<size_t>(j)], w));
  return best;
}
}  // namespace

KMeansColourRecord diagnose_kmeans_colours(const cv::Mat& frame, const estimation::kmeans::KMeansTrackerState& state,
                                           const Eigen::Vector2d& c, double a, double b, const Eigen::Vector3d& w) {
  KMeansColourRecord r;
  Eigen::Vector3d face = Eigen::Vector3d::Zero(), hair = Eigen::Vector3d::Zero();
  if (c.allFinite() && a > 0.0 && b > 0.0 && frame.type() == CV_8UC3) {
    const int v0 = std::max(0, static_cast<int>(std::floor(c.y() - b))), v1 = std::min(frame.rows - 1, static_cast<int>(std::ceil(c.y() + b)));
    const int u0 = std::max(0, static_cast<int>(std::floor(c.x() - a))), u1 = std::min(frame.cols - 1, static_cast<int>(std::ceil(c.x() + a)));
    for (int v = v0; v <= v1; ++v) {
      const auto* row = frame.ptr<cv::Vec3b>(v);
      const double dv = (v - c.y()) / b;
      for (int u = u0; u <= u1; ++u) {
        const double du = (u - c.x()) / a;
        if (du * du + dv * dv > 0.64) continue;
        const bool is_face = dv > -0.45, is_hair = dv < -0.65;
        if (!is_face && !is_hair) continue;
        const auto yuv = estimation::kmeans::bgr_to_yuv(row[u][0], row[u][1], row[u][2]);
        const Eigen::Vector3d p(yuv[0], yuv[1], yuv[2]);
        if (is_face) {
          face += p;
          ++r.face_pixels;
        } else {
          hair += p;
          ++r.hair_pixels;
        }
      }
    }
  }
  if (r.face_pixels > 0) r.face_yuv = face / r.face_pixels;
  if (r.hair_pixels > 0) r.hair_yuv = hair / r.hair_pixels;
  r.n_target = state.n_target;
  for (int i = 0; i < state.n_target; ++i) {
    const auto& f = state.target[static_cast<size_t>(i)];
    r.target_yuv[static_cast<size_t>(i)] = f.head<3>();
    r.target_position[static_cast<size_t>(i)] = Eigen::Vector2d((f[3] - c.x()) / a, (f[4] - c.y()) / b);
  }
  r.face_to_target = nearest(r.face_yuv, state.target, state.n_target, w);
  r.hair_to_target = nearest(r.hair_yuv, state.target, state.n_target, w);
  r.face_to_contour = nearest(r.face_yuv, state.non_target, state.m_non_target, w);
  r.hair_to_contour = nearest(r.hair_yuv, state.non_target, state.m_non_target, w);
  r.face_to_interior = nearest(r.face_yuv, state.interior, state.m_interior, w);
  r.hair_to_interior = nearest(r.hair_yuv, state.interior, state.m_interior, w);
  r.contour_samples = state.m_non_target;
  r.interior_centres = state.m_interior;
  for (int j = 0; j < state.m_non_target; ++j) r.saturated_samples += state.non_target[static_cast<size_t>(j)][0] >= 250.0;
  r.target_pixels = state.target_pixels;
  r.head_area_px = std::numbers::pi * a * b;
  return r;
}

}  // namespace saccade::systems::oike2007
