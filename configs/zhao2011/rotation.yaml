# Zhao et al. 2011, IV-A and Fig. 9: the red flower rotated on a circle 350 mm in front of the
# four-camera head at 5 rev/s, tracked with rendered 512 x 512 Bayer images in the loop at
# 500 fps. `saccade simulate` writes log.csv, position.png (a), strips.png (b), centroids.png (c),
# angles.png (d), predictor.png, summary.md and summary.json.
# Schema: systems/zhao2011/zhao2011_experiment.hpp. Every value the paper does not state is
# explained in docs/zhao2011.md.
experiment: zhao2011
duration_s: 2.0                  # Fig. 9: 2 s from t = 0
acquisition_s: 0.02
camera_head:
  file: camera_head.yaml
trajectory:
  kind: circle
  centre_m: [0.0, 0.0, 0.35]     # 35 cm in front of the head, Zhao et al. IV-A
  radius_m: 0.03                 # not stated: 30 mm (a hand turning the flower)
  rev_per_s: 5.0                 # five rotations per second
  phase_rad: 0.0
scene:
  background:
    enabled: true
    distance: 1.5
    seed: 1
    patches: 150        # 10-50 cm rectangles: few hard edges (docs/zhao2011.md, demosaic fringes)
    min_patch: 0.1
    max_patch: 0.5
    excluded_half_width_deg: 40   # no background hue within 40 deg of red
camera:
  frame_rate: 500
  exposure: 0.001
  white_level_dn: 220
  noise: true
  max_subsamples: 8
  subsample_pixels: 1.0
render:
  quality: fast                  # reference | fast (docs/renderer.md, "Fast mode"; fidelity on the tracking window);
                                 # camera.max_subsamples and camera.subsample_pixels apply to reference mode
  threads: 2                     # the four cameras of an instant two at a time, each frame's rows over 2
                                 # threads: the same run bit for bit for any count (docs/renderer.md, "Threads")
vision:
  min_mass: 1
  window_px: 128                 # tracking window around the last centroid (not in the paper; docs/zhao2011.md, section 9)
controller:
  image_target: principal_point
  max_correction_rad: 0.5
  fallback_depth_m: 0.35
  feed_forward: true             # reference rate along the Kalman velocity (not in the paper; docs/zhao2011.md)
  weights: selected              # eq. (16)'s ramps collapsed onto eq. (7)'s switching points (not in the paper); eq16: the paper's
predictor:
  enabled: true
  sigma_a_mps2: 50.0             # 5 rev/s on 30 mm: centripetal acceleration 30 m/s^2
  sigma_r_m: [0.0005, 0.0005, 0.005]
  lead_s: 0.0025
  max_coast: 25
  gate_sigma: 8.0                # reject triangulations of a wrong pair (docs/zhao2011.md)
compare_predictor: true
velocity_observer:
  enabled: true
  bandwidth_hz: 40
servo:
  pan:
    pid: {period: 0.002, kp: 200.0, kd: 0.6, derivative_filter_time: 5.0e-4, output_min: -24.0, output_max: 24.0}
    velocity_gain: 0.0
    feed_forward_gain: motor     # K N + R b / (N K) + K_d of the platform's motor (controllers/joint_servo.hpp)
  tilt:
    pid: {period: 0.002, kp: 200.0, kd: 0.6, derivative_filter_time: 5.0e-4, output_min: -24.0, output_max: 24.0}
    velocity_gain: 0.0
    feed_forward_gain: motor     # K N + R b / (N K) + K_d of the platform's motor (controllers/joint_servo.hpp)
acquisition: point_at_target
simulator:
  method: bdf
  rtol: 1.0e-6
  atol: 1.0e-9
strips:                          # Fig. 9(b): six frames every 0.03 s from t = 0.46 s
  start_s: 0.46
  period_s: 0.03
  count: 6
