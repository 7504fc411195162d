// Zhao et al. vision stage as a sampled block with one frame of latency; see zhao_vision_block.hpp.
#include "estimation/zhao_vision_block.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace saccade::estimation {

namespace {
BayerHueFrontEnd make_front_end(const ZhaoVisionParams& p) {
  if (!(std::isfinite(p.period) && p.period > 0.0)) {
    throw std::invalid_argument(fmt::format("ZhaoVisionParams.period must be finite and > 0 (got {})", p.period));
  }
  if (!(std::isfinite(p.offset) && p.offset >= 0.0)) {
    throw std::invalid_argument(fmt::format("ZhaoVisionParams.offset must be finite and >= 0 (got {})", p.offset));
  }
  if (p.min_mass < 1) throw std::invalid_argument(fmt::format("ZhaoVisionParams.min_mass must be >= 1 (got {})", p.min_mass));
  if (p.window != 0 && (p.window < 4 || p.window % 2 != 0 || p.window > p.width || p.window > p.height)) {
    throw std::invalid_argument(
        fmt::format("ZhaoVisionParams.window must be 0 or even, >= 4 and <= the frame size (got {})", p.window));
  }
  return BayerHueFrontEnd(p.thresholds, p.pattern, p.width, p.height);
}

int status_code(StereoStatus s) {
  switch (s) {
    case StereoStatus::kPair: return 0;
    case StereoStatus::kHaltNoCleanCamera: return 1;
    case StereoStatus::kHaltOnlyCameraOne: return 2;
    case StereoStatus::kHaltNoCleanPartner: return 3;
  }
  return 1;
}
}  // namespace

ZhaoVisionBlock::ZhaoVisionBlock(ZhaoVisionParams params) : params_(params), front_end_(make_front_end(params_)) {
  if (params_.window > 0) window_front_end_.emplace(params_.thresholds, params_.pattern, params_.window, params_.window);
  for (int i = 1; i <= kZhaoCameraCount; ++i) {
    declare_input(model::PortSpec::image(fmt::format("frame_{}", i), params_.height, params_.width, CV_8UC1));
  }
  declare_input(model::PortSpec::vector("angles", 2, "rad"));
  declare_output(model::PortSpec::vector("centroids", 2 * kZhaoCameraCount, "px"));
  declare_output(model::PortSpec::vector("mass", kZhaoCameraCount, "1"));
  declare_output(model::PortSpec::vector("border", kZhaoCameraCount, "1"));
  declare_output(model::PortSpec::vector("pair", 2, "1"));
  declare_output(model::PortSpec::vector("status", 1, "1"));
  declare_output(model::PortSpec::vector("frame_angles", 2, "rad"));
  declare_output(model::PortSpec::vector("frame_valid", 1, "1"));
  declare_discrete_state(kStateSize);
}

int ZhaoVisionBlock::window_origin(double centre, int window, int size) {
  centre = std::clamp(centre, -1e6, 1e6);  // before the int cast
  const int o = 2 * static_cast<int>(std::lround(0.5 * (centre - 0.5 * (window - 1))));
  return std::clamp(o, 0, size - window);
}

bool ZhaoVisionBlock::direct_feedthrough(int /*input_port*/, int /*output_port*/) const { return false; }

void ZhaoVisionBlock::update(double /*t*/, const model::BlockState& x, const model::InputPorts& u,
                             Eigen::Ref<Eigen::VectorXd> xd_next) const {
  // Zhao et al. III-B steps (1)-(3), eq. (8)-(12), for each camera's frame of this instant.
  bool ok = true;
  for (int i = 0; i < kZhaoCameraCount; ++i) {
    ImageMoments m;
    const double m0_prev = x.xd[4 * i];
    if (window_front_end_ && m0_prev >= 1.0 && x.xd[18] > 0.5) {
      // The window around the previous centroid (file comment).
      const int w = params_.window;
      const int x0 = window_origin(x.xd[4 * i + 1] / m0_prev, w, params_.width);
      const int y0 = window_origin(x.xd[4 * i + 2] / m0_prev, w, params_.height);
      const cv::Mat window = u.frame(i)(cv::Rect(x0, y0, w, w));
      if (window_front_end_->process(window, m) != FrontEndStatus::kOk) {
        ok = false;
        m = ImageMoments{};
      }
      m.mx += static_cast<std::int64_t>(x0) * m.m0;  // eq. (10) in frame coordinates
      m.my += static_cast<std::int64_t>(y0) * m.m0;
      const bool on_frame_edge = x0 == 0 || y0 == 0 || x0 + w == params_.width || y0 + w == params_.height;
      if (!on_frame_edge) m.n_b = 0;  // eq. (12): no pixel of the window is on the image border
    } else if (front_end_.process(u.frame(i), m) != FrontEndStatus::kOk) {
      ok = false;
      m = ImageMoments{};
    }
    xd_next.segment<4>(4 * i) << static_cast<double>(m.m0), static_cast<double>(m.mx), static_cast<double>(m.my),
        static_cast<double>(m.n_b);
  }
  xd_next.segment<2>(16) = u[kAngles];
  xd_next[18] = ok ? 1.0 : 0.0;
}

void ZhaoVisionBlock::output(double /*t*/, const model::BlockState& x, const model::InputPorts& /*u*/,
                             model::OutputPorts& y) const {
  const Eigen::VectorXd& s = x.xd;
  const bool valid = s[18] > 0.5;
  std::array<CameraBorderState, kZhaoCameraCount> border{};
  for (int i = 0; i < kZhaoCameraCount; ++i) {
    const double m0 = valid ? s[4 * i] : 0.0;
    ImageMoments m;
    m.m0 = static_cast<std::int64_t>(m0);
    m.mx = static_cast<std::int64_t>(s[4 * i + 1]);
    m.my = static_cast<std::int64_t>(s[4 * i + 2]);
    m.n_b = valid ? static_cast<std::int64_t>(s[4 * i + 3]) : 0;
    y[kCentroids].segment<2>(2 * i) = m.centroid();  // Zhao et al., eq. (11); NaN when M0 = 0
    y[kMass][i] = static_cast<double>(m.m0);
    y[kBorder][i] = static_cast<double>(m.n_b);
    border[static_cast<size_t>(i)] = {m.m0, m.n_b};
  }
  // Zhao et al., eq. (13) with the halt / restart rule (stereo_pair_selection.hpp).
  const StereoSelection sel = select_stereo_pair(border, params_.min_mass);
  y[kPair] << sel.i_s, sel.partner;
  y[kStatus][0] = status_code(sel.status);
  y[kFrameAngles] = s.segment<2>(16);
  y[kFrameValid][0] = valid ? 1.0 : 0.0;
}

}  // namespace saccade::estimation
