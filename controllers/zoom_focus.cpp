// Focus table, its calibration sweep, and the zoom/focus command block; see zoom_focus.hpp.
#include "controllers/zoom_focus.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/optics/thin_lens.hpp"

namespace saccade::controllers {

FocusTable::FocusTable(std::vector<double> distances, std::vector<double> positions)
    : distances_(std::move(distances)), positions_(std::move(positions)) {
  if (distances_.size() < 2 || distances_.size() != positions_.size()) {
    throw std::invalid_argument("focus table: distances and positions need the same length >= 2");
  }
  for (size_t i = 0; i < distances_.size(); ++i) {
    if (!(distances_[i] > 0.0) || (i > 0 && !(distances_[i] > distances_[i - 1]))) {
      throw std::invalid_argument(fmt::format("focus table: distances[{}] must be > 0 and increasing", i));
    }
    if (!(positions_[i] >= 0.0 && positions_[i] <= 1.0)) {
      throw std::invalid_argument(fmt::format("focus table: positions[{}] must lie in [0, 1]", i));
    }
  }
}

FocusTable FocusTable::from_yaml(const model::config::ConfigNode& node) {
  auto d = node.get_list<double>("distances");
  auto p = node.get_list<double>("positions");
  return node.build([&] { return FocusTable(std::move(d), std::move(p)); });
}

FocusTable FocusTable::from_lens_map(const model::optics::LensMap& map, double focal_length, std::vector<double> distances) {
  const double zoom = map.zoom_for_focal_length(focal_length);
  std::vector<double> positions;
  for (double d : distances) positions.push_back(std::clamp(map.focus_for_distance(d, zoom), 0.0, 1.0));
  return FocusTable(std::move(distances), std::move(positions));
}

double FocusTable::position_for(double z) const {
  if (z <= distances_.front()) return positions_.front();
  if (z >= distances_.back()) return positions_.back();
  const auto it = std::upper_bound(distances_.begin(), distances_.end(), z);
  const size_t i = static_cast<size_t>(it - distances_.begin());
  const double s = (z - distances_[i - 1]) / (distances_[i] - distances_[i - 1]);
  return positions_[i - 1] + s * (positions_[i] - positions_[i - 1]);
}

FocusTable calibrate_focus_table(const model::plants::FocusMechanismParams& focus, double focal_length,
                                 double f_number, const std::vector<double>& distances, int sweep_samples) {
  focus.validate();
  if (sweep_samples < 3) throw std::invalid_argument("calibrate_focus_table: sweep_samples must be >= 3");
  const auto blur = [&](double p, double z) {
    const double a = focus.in_focus_distance(p);
    if (!(a > focal_length)) return 1.0;  // focused inside the focal length: not a valid setting
    return model::optics::ThinLens(focal_length, f_number, a).circle_of_confusion(z);
  };
  std::vector<double> positions;
  double last = -1.0;
  for (size_t k = 0; k < distances.size(); ++k) {
    const double z = distances[k];
    if (!(z > focal_length) || (k > 0 && !(z > last))) {
      throw std::invalid_argument(fmt::format("calibrate_focus_table: distances[{}] must be > f and increasing", k));
    }
    last = z;
    int best = 0;
    double best_blur = blur(0.0, z);
    for (int i = 1; i < sweep_samples; ++i) {
      const double c = blur(static_cast<double>(i) / (sweep_samples - 1), z);
      if (c < best_blur) best_blur = c, best = i;
    }
    // Golden-section refinement on the bracket around the best sample (the blur is unimodal in p).
    double lo = std::max(0, best - 1) / static_cast<double>(sweep_samples - 1);
    double hi = std::min(sweep_samples - 1, best + 1) / static_cast<double>(sweep_samples - 1);
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = blur(x1, z), f2 = blur(x2, z);
    while (hi - lo > 1e-9) {
      if (f1 <= f2) {
        hi = x2, x2 = x1, f2 = f1;
        x1 = hi - g * (hi - lo), f1 = blur(x1, z);
      } else {
        lo = x1, x1 = x2, f1 = f2;
        x2 = lo + g * (hi - lo), f2 = blur(x2, z);
      }
    }
    positions.push_back(0.5 * (lo + hi));
  }
  return FocusTable(distances, std::move(positions));
}

void ZoomFocusParams::validate() const {
  auto bad = [](const char* field, const char* what) {
    throw std::invalid_argument(fmt::format("zoom/focus control: {} {}", field, what));
  };
  if (camera != 0 && camera != 1) bad("camera", "must be 0 (left) or 1 (right)");
  if (!(std::isfinite(reference_focal_length) && reference_focal_length > 0.0)) bad("reference_focal_length", "must be > 0");
  if (!(std::isfinite(reference_distance) && reference_distance >= 0.0)) bad("reference_distance", "must be >= 0");
  if (!(hold_focus_position >= 0.0 && hold_focus_position <= 1.0)) bad("hold_focus_position", "must lie in [0, 1]");
  if (!(std::isfinite(period) && period > 0.0)) bad("period", "must be > 0");
  if (!(std::isfinite(offset) && offset >= 0.0)) bad("offset", "must be >= 0");
}

ZoomFocusController::ZoomFocusController(const ZoomFocusParams& params, FocusTable table)
    : params_(params), table_(std::move(table)) {
  params_.validate();
  declare_input(model::PortSpec::vector("distance", 2, "m"));
  declare_output(model::PortSpec::vector("focal_length_command", 1, "m"));
  declare_output(model::PortSpec::vector("focus_command", 1, "1"));
  declare_discrete_state(4);
}

model::BlockState ZoomFocusController::initial_state() const {
  Eigen::VectorXd xd(4);
  const bool have = params_.reference_distance > 0.0;
  xd << (have ? 1.0 : 0.0), params_.reference_distance, params_.reference_focal_length, params_.hold_focus_position;
  return model::BlockState{Eigen::VectorXd(), xd};
}

ZoomFocusController::Commands ZoomFocusController::compute(const model::BlockState& x,
                                                           const model::InputPorts& u) const {
  Commands c{x.xd[0] > 0.5, x.xd[1], x.xd[2], x.xd[3]};
  const double z = u[0][params_.camera];
  if (!(std::isfinite(z) && z > 0.0)) return c;  // no stereo distance this frame: hold
  if (!c.have_ref) c.have_ref = true, c.z_ref = z;
  c.f_cmd = params_.zoom_control ? params_.reference_focal_length * z / c.z_ref : params_.reference_focal_length;
  c.p_cmd = params_.focus_control ? table_.position_for(z) : params_.hold_focus_position;
  return c;
}

void ZoomFocusController::update(double, const model::BlockState& x, const model::InputPorts& u,
                                 Eigen::Ref<Eigen::VectorXd> xd_next) const {
  const auto c = compute(x, u);
  xd_next << (c.have_ref ? 1.0 : 0.0), c.z_ref, c.f_cmd, c.p_cmd;
}

void ZoomFocusController::output(double, const model::BlockState& x, const model::InputPorts& u,
                                 model::OutputPorts& y) const {
  const auto c = compute(x, u);
  y[0][0] = c.f_cmd;
  y[1][0] = c.p_cmd;
}

void ZoomFocusController::output_and_update(double, const model::BlockState& x, const model::InputPorts& u,
                                            model::OutputPorts& y, Eigen::Ref<Eigen::VectorXd> xd_next) const {
  const auto c = compute(x, u);
  xd_next << (c.have_ref ? 1.0 : 0.0), c.z_ref, c.f_cmd, c.p_cmd;
  y[0][0] = c.f_cmd;
  y[1][0] = c.p_cmd;
}

}  // namespace saccade::controllers
