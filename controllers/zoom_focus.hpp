// Zoom and focus control of Oike et al. (2007), Sec. 5 and 6.3: from the stereo distance Z of
// the target, the zoom keeps the target's image size constant and the focus follows Z through a
// distance -> focus-position table measured beforehand ("the relationship between the distance
// and the best focus value which has already been known by pre-experiment"). The pre-experiment
// is calibrate_focus_table(): it sweeps the focus mechanism's positions and records, per
// distance, the one that minimises the thin-lens blur circle of a point at that distance; or,
// from images, `saccade identify focus`, whose lens map FocusTable::from_lens_map samples.
#pragma once

#include <optional>
#include <vector>

#include "model/block.hpp"
#include "model/config/yaml_config.hpp"
#include "model/optics/lens_map.hpp"
#include "model/plants/focus_mechanism.hpp"

namespace saccade::controllers {

/// Best focus position per target distance, piecewise linear in between (clamped outside).
class FocusTable {
 public:
  /// @throws std::invalid_argument unless distances are > 0 and strictly increasing, positions
  ///         are in [0, 1], both lists have the same length >= 2.
  FocusTable(std::vector<double> distances, std::vector<double> positions);
  /// Reads `distances` and `positions` (lists). @throws model::config::ConfigError
  static FocusTable from_yaml(const model::config::ConfigNode& node);
  /// The table of an identified lens map (model/optics/lens_map.hpp, `saccade identify
  /// focus`) instead of the thin-lens inversion: p(d) = map.focus_for_distance(d, z) at the
  /// zoom z of `focal_length`, clamped into [0, 1], at `distances`. Exact for a parfocal lens;
  /// for another the zoom's change along a run is neglected (docs/focus-identification.md).
  /// @throws std::invalid_argument as the constructor.
  static FocusTable from_lens_map(const model::optics::LensMap& map, double focal_length, std::vector<double> distances);

  /// Focus position for distance z [m] (linear interpolation, clamped to the table's ends).
  [[nodiscard]] double position_for(double distance) const;
  [[nodiscard]] const std::vector<double>& distances() const { return distances_; }
  [[nodiscard]] const std::vector<double>& positions() const { return positions_; }

 private:
  std::vector<double> distances_, positions_;
};

/// The pre-experiment: for each distance z, sweep the focus position p over `sweep_samples`
/// equally spaced values in [0, 1], evaluate the blur-circle diameter c(z) of a thin lens with
/// focal length f and f-number F focused at a(p) (ThinLens::circle_of_confusion), take the best
/// sample and refine it by golden-section search between its neighbours (to 1e-9 in p).
/// @throws std::invalid_argument if distances are not > f and increasing or sweep_samples < 3.
[[nodiscard]] FocusTable calibrate_focus_table(const model::plants::FocusMechanismParams& focus,
                                               double focal_length, double f_number,
                                               const std::vector<double>& distances, int sweep_samples = 101);

struct ZoomFocusParams {
  int camera = 0;                 ///< which element of the distance input (0 left, 1 right)
  bool zoom_control = true;       ///< false: hold reference_focal_length
  bool focus_control = true;      ///< false: hold hold_focus_position
  double reference_focal_length = 0.012;  ///< f_ref [m], the zoom at the reference distance
  double reference_distance = 0.0;        ///< Z_ref [m]; 0: the first valid distance measured
  double hold_focus_position = 0.5;       ///< focus command without focus control
  double period = 1.0 / 30.0;     ///< [s]
  double offset = 0.0;            ///< [s]

  /// @throws std::invalid_argument naming the field.
  void validate() const;
};

/// Zoom and focus commands for one camera, a sampled block.
///   zoom:  f_cmd = f_ref Z / Z_ref   (image size ~ f / Z stays at its size at Z_ref)
///   focus: p_cmd = table(Z)
/// Z is this camera's stereo distance; when it is not finite (no triangulation) the last
/// commands are held. State x_d = [have Z_ref, Z_ref, last f_cmd, last p_cmd].
///
/// | port                 | dir | size | unit |                      |
/// |----------------------|-----|------|------|----------------------|
/// | distance             | in  | 2    | m    | stereo distance per camera |
/// | focal_length_command | out | 1    | m    | to the zoom lens     |
/// | focus_command        | out | 1    | 1    | to the focus mechanism |
class ZoomFocusController final : public model::Block {
 public:
  /// @throws std::invalid_argument naming the field.
  ZoomFocusController(const ZoomFocusParams& params, FocusTable table);
  [[nodiscard]] std::optional<model::Period> period() const override {
    return model::Period{params_.period, params_.offset};
  }
  [[nodiscard]] model::BlockState initial_state() const override;
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
  /// compute() once for the outputs and the next state.
  void output_and_update(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y,
                         Eigen::Ref<Eigen::VectorXd> xd_next) const override;

 private:
  struct Commands {
    bool have_ref;
    double z_ref, f_cmd, p_cmd;
  };
  [[nodiscard]] Commands compute(const model::BlockState& x, const model::InputPorts& u) const;
  ZoomFocusParams params_;
  FocusTable table_;
};

}  // namespace saccade::controllers
