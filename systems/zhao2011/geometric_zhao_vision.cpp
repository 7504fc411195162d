// The ideal point measurement that `verify` stands in for Zhao et al.'s cameras and vision
// stage; see geometric_zhao_vision.hpp.
#include "systems/zhao2011/geometric_zhao_vision.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "estimation/stereo_pair_selection.hpp"

namespace saccade::systems::zhao2011 {

GeometricZhaoVision::GeometricZhaoVision(model::optics::CameraHead head, double period, double offset, double exposure)
    : head_(std::move(head)), period_(period), offset_(offset), exposure_(exposure) {
  if (head_.camera_count() != estimation::kZhaoCameraCount)
    throw std::invalid_argument(fmt::format("GeometricZhaoVision needs {} cameras (got {})", estimation::kZhaoCameraCount,
                                            head_.camera_count()));
  if (!(std::isfinite(period_) && period_ > 0.0)) throw std::invalid_argument("GeometricZhaoVision period must be > 0");
  if (!(std::isfinite(offset_) && offset_ >= 0.0)) throw std::invalid_argument("GeometricZhaoVision offset must be >= 0");
  if (!(std::isfinite(exposure_) && exposure_ >= 0.0 && exposure_ <= period_))
    throw std::invalid_argument("GeometricZhaoVision exposure must be in [0, period]");
  declare_input(model::PortSpec::vector("angles", 2, "rad"));
  declare_input(model::PortSpec::vector("rates", 2, "rad/s"));
  declare_input(model::PortSpec::vector("target", 3, "m"));
  declare_output(model::PortSpec::vector("centroids", 2 * estimation::kZhaoCameraCount, "px"));
  declare_output(model::PortSpec::vector("mass", estimation::kZhaoCameraCount, "1"));
  declare_output(model::PortSpec::vector("border", estimation::kZhaoCameraCount, "1"));
  declare_output(model::PortSpec::vector("pair", 2, "1"));
  declare_output(model::PortSpec::vector("status", 1, "1"));
  declare_output(model::PortSpec::vector("frame_angles", 2, "rad"));
  declare_output(model::PortSpec::vector("frame_valid", 1, "1"));
  declare_discrete_state(kStateSize);
}

bool GeometricZhaoVision::direct_feedthrough(int, int) const { return false; }

void GeometricZhaoVision::update(double, const model::BlockState&, const model::InputPorts& u,
                                 Eigen::Ref<Eigen::VectorXd> xd_next) const {
  const Eigen::Vector2d q(u[kAngles]), qdot(u[kRates]);
  const Eigen::Vector3d p(u[kTarget]);
  const int nodes = exposure_ > 0.0 ? kExposureSamples : 1;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 1; i <= estimation::kZhaoCameraCount; ++i) {
    const auto& K = head_.camera(i).intrinsics;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    bool seen = true;
    for (int j = 0; j < nodes && seen; ++j) {
      const double s = -exposure_ * (j + 0.5) / nodes;  // s - t_k, midpoint rule over [-e, 0]
      const Eigen::Vector2d qs = q + qdot * s;
      const auto c = K.project(head_.X_WC(i, qs[0], qs[1]).inverse() * p);
      seen = c && c->x() >= -0.5 && c->y() >= -0.5 && c->x() <= K.width() - 0.5 && c->y() <= K.height() - 0.5;
      if (seen) sum += *c;
    }
    xd_next.segment<2>(2 * (i - 1)) = seen ? Eigen::Vector2d(sum / nodes) : Eigen::Vector2d(nan, nan);
    xd_next[8 + (i - 1)] = seen ? 1.0 : 0.0;
  }
  xd_next.segment<2>(12) = q;
  xd_next[14] = 1.0;
}

void GeometricZhaoVision::output(double, const model::BlockState& x, const model::InputPorts&, model::OutputPorts& y) const {
  const Eigen::VectorXd& s = x.xd;
  std::array<estimation::CameraBorderState, estimation::kZhaoCameraCount> border{};
  for (int i = 0; i < estimation::kZhaoCameraCount; ++i) {
    const bool seen = s[8 + i] > 0.5;
    y[0].segment<2>(2 * i) = s.segment<2>(2 * i);
    y[1][i] = seen ? 1.0 : 0.0;
    y[2][i] = 0.0;
    border[static_cast<size_t>(i)] = {seen ? 1 : 0, 0};
  }
  // Zhao et al., eq. (13) on the point's visibility (n_b = 0).
  const estimation::StereoSelection sel = estimation::select_stereo_pair(border, 1);
  y[3] << sel.i_s, sel.partner;
  y[4][0] = sel.status == estimation::StereoStatus::kPair ? 0.0 : 1.0;
  y[5] = s.segment<2>(12);
  y[6][0] = s[14];
}

}  // namespace saccade::systems::zhao2011
