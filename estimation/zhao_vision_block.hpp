// The vision stage of Zhao et al. III-B steps (1)-(3) as a sampled block: the four cameras'
// raw Bayer frames in, the per-camera moments, centroids and borderline counts (eq. 8-12, the
// fused front end of bayer_front_end.hpp) and the stereo pair of eq. (13) out, with one frame
// of processing latency modelled explicitly: the features a frame yields at t_k are stored in
// the block's state and appear on its outputs at t_{k+1} (the paper's FPGA + PC pipeline
// delivers the result of frame k while frame k+1 is being exposed). The platform angles at the
// frame instant are latched with the features, so downstream blocks know the head pose the
// centroids belong to.
//
// Tracking window (not in the paper, off by default: `window` = 0): the moments of a camera's
// frame k are taken over a window x window region centred on that camera's centroid of frame
// k-1 (the classic self-windowing of high-speed vision: the object moves a few pixels per
// frame at 500 fps), instead of the whole frame; eq. (8)-(12) are applied as written to the
// window's pixels. Why: the renderer draws the background with hard edges and no optical
// low-pass, and the bilinear demosaic turns some of them into rows of red-passing pixels
// (docs/zhao2011.md, "Demosaic fringes"); a window keeps those far from the object out of M0,
// MX, MY. A camera that did not see the object in frame k-1 is measured over the whole frame.
// eq. (12) on a window: when the window lies inside the frame none of its pixels is on the
// image border, n_b = 0; when it is clamped against a frame edge the front end's count over the
// window's edges is used (it includes that frame edge; conservative).
#pragma once

#include <Eigen/Core>

#include <optional>

#include "estimation/bayer_front_end.hpp"
#include "estimation/stereo_pair_selection.hpp"
#include "model/block.hpp"

namespace saccade::estimation {

/// Parameters of the vision block.
struct ZhaoVisionParams {
  HueThresholds thresholds = zhao2011_red_flower_thresholds();  ///< eq. (8)
  BayerPattern pattern = BayerPattern::kRGGB;
  int width = 512;                 ///< frame width [px] (Zhao et al.: 512)
  int height = 512;                ///< frame height [px]
  double period = 0.002;           ///< T [s] (500 fps)
  double offset = 0.0;             ///< first instant [s]
  std::int64_t min_mass = 1;       ///< M0 that counts as seeing the object (eq. (13) decision)
  int window = 0;                  ///< tracking window side [px] (even, >= 4, <= width and height); 0: whole frame (the paper)
};

/// The vision stage as a sampled block.
///
/// | port         | dir | size      | unit | |
/// |--------------|-----|-----------|------|-|
/// | frame_1..4   | in  | frame W x H CV_8UC1 | | raw Bayer frame of camera i (exposure ending at t_k)
/// | angles       | in  | 2         | rad  | platform [pan, tilt] at t_k
/// | centroids    | out | 8         | px   | c_i (eq. 11) at 2(i-1), 2(i-1)+1; NaN when M0 = 0
/// | mass         | out | 4         | 1    | M0_i (eq. 9)
/// | border       | out | 4         | 1    | n_b,i (eq. 12)
/// | pair         | out | 2         | 1    | [i_s, i_s - 1] (eq. 13); [0, 0] when halted
/// | status       | out | 1         | 1    | StereoStatus as 0 pair, 1 no clean camera, 2 only camera 1, 3 no clean partner
/// | frame_angles | out | 2         | rad  | the angles latched with the frame
/// | frame_valid  | out | 1         | 1    | 0 before the first frame and after a bad frame
///
/// Every output is the previous frame's (t_{k-1}): one frame of latency. Discrete state:
/// [M0, MX, MY, n_b] per camera (16), the latched angles (2), frame_valid (1). No direct
/// feedthrough. A frame of the wrong type or size is a wiring error caught by the diagram's
/// port check; should process() still refuse a frame, frame_valid becomes 0 for that frame.
class ZhaoVisionBlock final : public model::Block {
 public:
  static constexpr int kAngles = 4;  ///< input index (frames are inputs 0..3)
  static constexpr int kCentroids = 0;
  static constexpr int kMass = 1;
  static constexpr int kBorder = 2;
  static constexpr int kPair = 3;
  static constexpr int kStatus = 4;
  static constexpr int kFrameAngles = 5;
  static constexpr int kFrameValid = 6;
  static constexpr int kStateSize = 19;

  /// @throws std::invalid_argument naming the bad field
  explicit ZhaoVisionBlock(ZhaoVisionParams params);
  [[nodiscard]] const ZhaoVisionParams& params() const { return params_; }
  [[nodiscard]] const BayerHueFrontEnd& front_end() const { return front_end_; }
  /// Origin (column or row) of the tracking window of side `window` around `centre` [px] in a
  /// frame `size` px wide or high: an even pixel, so the window's Bayer phase is the frame's,
  /// clamped inside the frame (a centre far off the frame is clamped first).
  [[nodiscard]] static int window_origin(double centre, int window, int size);

  [[nodiscard]] std::optional<model::Period> period() const override { return model::Period{params_.period, params_.offset}; }
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
  [[nodiscard]] bool direct_feedthrough(int input_port, int output_port) const override;

 private:
  ZhaoVisionParams params_;
  BayerHueFrontEnd front_end_;
  std::optional<BayerHueFrontEnd> window_front_end_;  ///< window x window, when window > 0
};

}  // namespace saccade::estimation
