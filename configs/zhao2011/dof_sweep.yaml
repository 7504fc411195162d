# Zhao et al. 2011, II-A/C and Fig. 6, measured in images: the flower at rest on the head's axis,
# stepped from 150 to 1300 mm; at each depth every camera renders frames_per_depth frames (each
# its own noise seed) with the reference renderer, and the system's vision front end measures
# them, with the lens blur and without it. `saccade simulate` writes dof_measured.csv,
# dof_measured.png (the measured error next to E_i(z) of eq. (3)), summary.md and summary.json.
# Schema: systems/zhao2011/dof_sweep.hpp; method and results: docs/zhao2011.md section 10.
experiment: zhao2011_dof_sweep
camera_head:
  file: camera_head.yaml         # the shipped head: lenses, 2x2 array of 23 mm, computed switching points
sweep:
  near_m: 0.15                   # 150 mm
  far_m: 1.30                    # 1300 mm
  step_m: 0.025                  # 25 mm: 47 depths
  frames_per_depth: 16           # frames per depth: each its own noise seed and sub-pixel offset
scene:
  background:
    enabled: false               # a black background: the lens's blur of the flower alone, without the
                                 # demosaic fringes of a patterned background (docs/zhao2011.md section 5)
camera:
  frame_rate: 500                # Zhao et al. III-B
  exposure: 0.001                # as the closed-loop configs (the flower is at rest: no motion blur)
  white_level_dn: 220
  noise: true
  max_subsamples: 8
  subsample_pixels: 1.0
render:
  quality: reference             # the yardstick (docs/renderer.md)
vision:
  min_mass: 1
  window_px: 0                   # the whole frame (the paper's front end): eq. (12) sees protrusion at the image border
