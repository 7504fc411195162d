// The background's eq. (8) pixels; see zhao2011_fringes.hpp.
#include "systems/zhao2011/zhao2011_fringes.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "estimation/bayer_front_end.hpp"
#include "model/diagram_builder.hpp"
#include "model/primitives/sources.hpp"
#include "model/simulator.hpp"
#include "systems/zhao2011/zhao2011_definition.hpp"

namespace saccade::systems::zhao2011 {

namespace {
// Adds the M0 of `frames` frames of each camera at the head pose `q` to `sum`.
void add_fringes_at(const Zhao2011Config& c, const Eigen::Vector2d& q, int frames, std::array<double, 4>& sum) {
  model::DiagramBuilder b;
  b.add<model::ConstantSource>("head_angles", q, "rad");
  b.add<model::ConstantSource>("head_rates", Eigen::VectorXd::Zero(2), "rad/s");
  const auto head = c.world_head ? c.world_head : std::make_shared<const model::optics::CameraHead>(c.head->head);
  const auto renderer = scene_renderer(c, false);
  for (int i = 1; i <= 4; ++i) {
    const std::string name = fmt::format("camera_{}", i);
    b.add<model::scene::CameraRenderBlock>(name, renderer, head, camera_render_settings(c, i));
    b.connect("head_angles.y", name + ".angles");
    b.connect("head_rates.y", name + ".rates");
  }
  model::Simulator sim(b.build(), c.simulator);
  std::vector<model::PortLocator> ports;
  for (int i = 1; i <= 4; ++i) ports.push_back(sim.diagram().output_locator(fmt::format("camera_{}.frame", i)));
  const estimation::BayerHueFrontEnd front_end(c.vision.thresholds, c.vision.pattern, c.vision.width, c.vision.height);
  int seen = 0;
  sim.add_monitor(model::Period{c.frame_period, 0.0}, ports, [&](double, const model::DiagramContext& ctx) {
    if (seen >= frames) return;
    ++seen;
    for (std::size_t i = 0; i < 4; ++i) {
      estimation::ImageMoments m;
      if (front_end.process(ctx.output(ports[i]).frame, m) != estimation::FrontEndStatus::kOk) {
        throw std::runtime_error(fmt::format("background_fringe_pixels: camera {}'s frame is not a {}x{} Bayer frame", i + 1,
                                             c.vision.width, c.vision.height));
      }
      sum[i] += static_cast<double>(m.m0);
    }
  });
  sim.advance_to((frames - 0.5) * c.frame_period);
  if (seen != frames) throw std::logic_error("background_fringe_pixels: frame count");
}
}  // namespace

std::array<double, 4> background_fringe_pixels(const Zhao2011Config& c, int frames, double spread) {
  if (frames < 1) throw std::invalid_argument("background_fringe_pixels: frames must be >= 1");
  if (!(spread >= 0.0)) throw std::invalid_argument("background_fringe_pixels: spread must be >= 0");
  std::array<double, 4> sum{};
  const Eigen::Vector2d q0 = start_angles(c);
  for (int a = -1; a <= 1; ++a) {
    for (int e = -1; e <= 1; ++e) add_fringes_at(c, q0 + spread * Eigen::Vector2d(a, e), frames, sum);
  }
  for (double& s : sum) s /= 9.0 * frames;
  return sum;
}

}  // namespace saccade::systems::zhao2011
