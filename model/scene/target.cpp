// Target albedo patterns; see target.hpp.
#include "model/scene/target.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "model/scene/colour.hpp"

namespace saccade::model::scene {

TargetPattern target_pattern_from_string(const std::string& name) {
  if (name == "solid") return TargetPattern::kSolid;
  if (name == "flower") return TargetPattern::kFlower;
  if (name == "doll") return TargetPattern::kDoll;
  if (name == "head") return TargetPattern::kHead;
  if (name == "checker") return TargetPattern::kChecker;
  throw std::invalid_argument(fmt::format("unknown target pattern '{}' (expected solid, flower, doll, head or checker)", name));
}

EllipsoidTarget::EllipsoidTarget(Eigen::Vector3d semi_axes, TargetPattern pattern, Eigen::Vector3d solid_hsv,
                                 double emission)
    : semi_axes_(std::move(semi_axes)), pattern_(pattern),
      solid_rgb_(hsv_to_rgb(solid_hsv.x(), solid_hsv.y(), solid_hsv.z())), emission_(emission) {
  if (!(semi_axes_.minCoeff() > 0.0) || !semi_axes_.allFinite()) {
    throw std::invalid_argument("target semi_axes must all be finite and > 0");
  }
  if (!(emission >= 0.0)) throw std::invalid_argument("target emission must be >= 0");
  if (pattern_ == TargetPattern::kDoll) {
    piece_rgb_ = {hsv_to_rgb(25.0, 0.45, 0.95), hsv_to_rgb(355.0, 0.85, 0.85), hsv_to_rgb(225.0, 0.8, 0.7)};
  } else if (pattern_ == TargetPattern::kHead) {
    piece_rgb_ = {hsv_to_rgb(22.0, 0.42, 0.9), hsv_to_rgb(25.0, 0.6, 0.18), Eigen::Vector3f::Zero()};
  }
}

EllipsoidTarget EllipsoidTarget::zhao2011_flower() {
  // 6 x 6 x 7 mm (Zhao et al. IV): 7 mm is the height (W y).
  return EllipsoidTarget(Eigen::Vector3d(0.003, 0.0035, 0.003), TargetPattern::kFlower);
}

Eigen::Vector3f EllipsoidTarget::albedo(const Eigen::Vector3d& n) const {
  switch (pattern_) {
    case TargetPattern::kSolid:
      return solid_rgb_;
    case TargetPattern::kFlower: {
      // Five petals wound around the vertical axis; folds darken and shift the hue slightly.
      const double azimuth = std::atan2(n.z(), n.x());
      const double petal = std::cos(5.0 * azimuth + 4.0 * n.y());
      const double fold = 0.5 + 0.5 * petal;
      const double hue = 352.0 + 12.0 * petal * (0.5 + 0.5 * n.y());
      return hsv_to_rgb(hue, 0.65 + 0.3 * fold, 0.45 + 0.5 * fold);
    }
    case TargetPattern::kDoll: {
      if (n.y() < -0.45) return piece_rgb_[0];  // head (up is -y): H 25 deg, S 0.45, V 0.95
      if (n.y() < 0.25) return piece_rgb_[1];   // top: 355, 0.85, 0.85
      return piece_rgb_[2];                     // bottom: 225, 0.8, 0.7
    }
    case TargetPattern::kHead: {
      const bool face = n.z() < 0.1 && n.y() > -0.55;  // towards the cameras, below the hairline
      return face ? piece_rgb_[0] : piece_rgb_[1];  // face: 22 deg, 0.42, 0.9; hair: 25 deg, 0.6, 0.18
    }
    case TargetPattern::kChecker: {
      const auto cell = static_cast<long>(std::floor(4.0 * (n.x() + 1.0)) + std::floor(4.0 * (n.y() + 1.0)));
      const float v = cell % 2 == 0 ? 0.9f : 0.1f;
      return Eigen::Vector3f(v, v, v);
    }
  }
  return solid_rgb_;
}

}  // namespace saccade::model::scene
