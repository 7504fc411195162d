// The lens devices are appended after the run's other devices (the cameras, the pan-tilt units
// and the loop clock keep their places), so the run's per-cycle log is unchanged.
#include "systems/runs/oike_zoom_focus.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hw/devsim/visca_devsim.hpp"
#include "hw/visca/visca_uri.hpp"
#include "hw/zoom_focus_uri.hpp"
#include "systems/oike2007/oike_experiments.hpp"

namespace saccade::systems {

namespace {
constexpr std::array<const char*, 2> kSide = {"left", "right"};
}  // namespace

std::optional<OikeZoomFocus> OikeZoomFocus::from_yaml(const model::config::ConfigNode& root, const oike2007::OikeSystemConfig& system,
                                                     hw::RunClock clock) {
  const auto node = root.optional_child("zoom_focus");
  if (!node) return std::nullopt;
  OikeZoomFocus z;
  z.defaults_ = hw::driver_defaults(clock);
  const auto truth = model::optics::LensMap::geometric_parfocal(system.zoom.min_focal_length, system.zoom.max_focal_length,
                                                                system.focus.near_distance, system.focus.far_distance);
  z.map_ = truth;
  if (const auto file = node->get_optional<std::string>("lens_map")) z.map_ = model::optics::LensMap::load_file(node->resolve_path(*file));
  z.initial_zoom_ = truth.zoom_for_focal_length(system.zoom.initial_focal_length);
  z.initial_focus_ = system.focus.initial_position;
  for (size_t i = 0; i < 2; ++i) {
    z.uris_[i] = node->get<std::string>(kSide[i]);
    hw::require_simulated_pan_tilt(clock, *node, kSide[i], z.uris_[i]);
    try {
      (void)hw::make_zoom_focus(z.uris_[i], fmt::format("lens_{}", kSide[i]), z.map_, z.defaults_);
    } catch (const std::invalid_argument& e) {
      node->fail(kSide[i], e.what());
    }
  }
  return z;
}

void OikeZoomFocus::add_bindings(hw::LoopConfig& loop) const {
  for (const std::string side : {"left", "right"}) {
    loop.bindings.push_back({"lens_" + side,
                             {{"focal_length", "focal_length_" + side}},
                             {{"focal_length_command", "focal_length_command_" + side}, {"focus_command", "focus_command_" + side}}});
  }
}

void OikeZoomFocus::wire(model::DiagramBuilder& b, const oike2007::OikeControllerPorts& ctl) const {
  for (size_t i = 0; i < 2; ++i) {
    const std::string side = kSide[i];
    const auto& p = ctl.cameras[i];
    for (const auto& to : p.focal_length) b.export_input("focal_length_" + side, to);
    b.export_output("focal_length_command_" + side, p.focal_length_command);
    b.export_output("focus_command_" + side, p.focus_command);
  }
}

std::array<std::unique_ptr<hw::ZoomFocusLoopDevice>, 2> OikeZoomFocus::make_devices(LensPositionMap& simulated) const {
  std::array<std::unique_ptr<hw::ZoomFocusLoopDevice>, 2> out;
  for (size_t i = 0; i < 2; ++i) {
    const std::string name = fmt::format("lens_{}", kSide[i]);
    out[i] = std::make_unique<hw::ZoomFocusLoopDevice>(name, hw::make_zoom_focus(uris_[i], name, map_, defaults_), uris_[i]);
    const std::string sim = hw::visca::devsim_camera_name(uris_[i]);
    if (sim.empty()) continue;
    const auto cam = hw::devsim::find_visca_devsim_camera(sim);
    if (!cam) continue;
    cam->model().set_lens(initial_zoom_, initial_focus_);  // the simulation's lens at t = 0
    simulated[name] = std::make_shared<hw::devsim::ViscaSimLensPositions>(cam->shared_model());
  }
  return out;
}

Fig12Log::Fig12Log(size_t capacity, const oike2007::OikeSystemConfig& system, std::shared_ptr<const hw::sim::SimulatedWorld> world)
    : system_(system), world_(std::move(world)) {
  for (size_t i = 0; i < 2; ++i) {
    cameras_[i] = world_->find(kSide[i]);
    if (cameras_[i]) centres_[i] = cameras_[i]->head->X_WC(cameras_[i]->render.camera_number, 0.0, 0.0).translation();
  }
  ball_diameter_ = 2.0 * world_->renderer()->scene().targets.front().shape.semi_axes().x();
  rows_.reserve(capacity);
}

void Fig12Log::on_cycle(const hw::CycleRecord& r, const model::DiagramContext&, const std::vector<hw::LoopDevice*>&) noexcept {
  if (rows_.size() == rows_.capacity()) return;
  Row row{};
  row.scene_t = world_->scene_time(r.deadline);
  const Eigen::Vector3d p = world_->renderer()->scene().targets.front().trajectory->at(row.scene_t).p_W;
  for (size_t i = 0; i < 2; ++i) {
    const hw::sim::SimCamera* c = cameras_[i];
    if (!c) {
      row.distance[i] = row.focal_length[i] = row.focus_distance[i] = row.size[i] = row.blur[i] = std::nan("");
      continue;
    }
    hw::sim::LensState lens{c->head->camera(c->render.camera_number).lens.focal_length(),
                            c->head->camera(c->render.camera_number).lens.focus_distance()};
    if (c->lens) lens = c->lens->lens();
    row.distance[i] = (p - centres_[i]).norm();
    row.focal_length[i] = lens.focal_length;
    row.focus_distance[i] = lens.focus_distance;
    const auto m = oike2007::fig12_measures(system_, ball_diameter_, lens.focal_length, lens.focus_distance, row.distance[i]);
    row.size[i] = m.size_px;
    row.blur[i] = m.blur_px;
  }
  rows_.push_back(row);
}

nlohmann::json Fig12Log::stats(const std::vector<std::pair<const char*, Series>>& series) const {
  nlohmann::json j = nlohmann::json::object();
  if (rows_.empty()) return j;
  for (const auto& [key, member] : series) {
    for (size_t i = 0; i < 2; ++i) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Row& r : rows_) {
        lo = std::min(lo, (r.*member)[i]);
        hi = std::max(hi, (r.*member)[i]);
      }
      j[key][kSide[i]] = {{"first", (rows_.front().*member)[i]}, {"last", (rows_.back().*member)[i]}, {"min", lo}, {"max", hi}};
    }
  }
  return j;
}

nlohmann::json Fig12Log::figures() const { return stats({{"size_px", &Row::size}, {"blur_px", &Row::blur}}); }

nlohmann::json Fig12Log::lens_figures() const {
  return stats({{"focal_length_m", &Row::focal_length}, {"focus_distance_m", &Row::focus_distance}, {"distance_m", &Row::distance}});
}

std::string Fig12Log::csv() const {
  std::string s = "scene_time,distance_left,distance_right,focal_length_left,focal_length_right,focus_distance_left,"
                  "focus_distance_right,size_px_left,size_px_right,blur_px_left,blur_px_right\n";
  for (const Row& r : rows_) {
    s += fmt::format("{:.6f},{:.4f},{:.4f},{:.6f},{:.6f},{:.4f},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f}\n", r.scene_t, r.distance[0],
                     r.distance[1], r.focal_length[0], r.focal_length[1], r.focus_distance[0], r.focus_distance[1], r.size[0],
                     r.size[1], r.blur[0], r.blur[1]);
  }
  return s;
}

}  // namespace saccade::systems
