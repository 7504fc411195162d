# Zhao et al. 2011, IV-B and Fig. 10: the red flower moved back and forth between 200 and
# 1200 mm in front of the four-camera head at 2 cycles/s, tracked with rendered 512 x 512 Bayer
# images in the loop at 500 fps. `saccade simulate` writes log.csv, position.png (a), strips.png
# (b), centroids.png (c), angles.png (d), predictor.png, summary.md and summary.json.
# Schema: systems/zhao2011/zhao2011_experiment.hpp. Every value the paper does not state is
# explained in docs/zhao2011.md.
experiment: zhao2011
duration_s: 2.0                  # Fig. 10: 2 s from t = 0
acquisition_s: 0.02              # the platform starts aimed at the target; settle 10 frames
camera_head:
  file: camera_head.yaml         # lenses, 2x2 array of 23 mm, switching points (computed)
trajectory:
  kind: back_and_forth
  xy_m: [0.0, 0.0]               # on the platform's home axis; the paper's (x, y) "relatively constant"
  z_near_m: 0.2                  # 20 cm, Zhao et al. IV-B
  z_far_m: 1.2                   # 120 cm
  frequency_hz: 2.0              # two cycles per second
scene:
  background:
    enabled: true
    distance: 1.5     # colour-patterned plane behind the far end of the motion
    seed: 1
    patches: 150        # 10-50 cm rectangles: few hard edges (docs/zhao2011.md, demosaic fringes)
    min_patch: 0.1
    max_patch: 0.5
    excluded_half_width_deg: 40   # no background hue within 40 deg of red
camera:
  frame_rate: 500             # Zhao et al. III-B
  exposure: 0.001              # not stated; 1 ms (half the frame period)
  white_level_dn: 220            # white surface at this exposure
  noise: true
  max_subsamples: 8              # motion-blur sub-exposures per frame
  subsample_pixels: 1.0
render:
  quality: fast                  # reference | fast (docs/renderer.md, "Fast mode"; fidelity on the tracking window);
                                 # camera.max_subsamples and camera.subsample_pixels apply to reference mode
  threads: 2                     # the four cameras of an instant two at a time, each frame's rows over 2
                                 # threads: the same run bit for bit for any count (docs/renderer.md, "Threads")
vision:
  min_mass: 1                    # a camera "sees" the object with at least 1 selected pixel
  window_px: 128                 # tracking window around the last centroid (not in the paper; docs/zhao2011.md, section 9)
controller:
  image_target: principal_point  # (255.5, 255.5); the paper's [256, 256] is allowed
  max_correction_rad: 0.5
  fallback_depth_m: 0.35
  feed_forward: true             # reference rate along the Kalman velocity (not in the paper; docs/zhao2011.md)
  weights: selected              # eq. (16)'s ramps collapsed onto eq. (7)'s switching points (not in the paper); eq16: the paper's
predictor:
  enabled: true                  # Kalman filter + latency-compensating prediction
  sigma_r_m: [0.0005, 0.0005, 0.005]
  lead_s: 0.0025                 # one frame of latency + half the exposure
  motion_model: constant_acceleration  # not in the paper: the constant-velocity model lags the 79 m/s^2 turn at the
                                 # near end by 3 mm, which adds to the aim jump at the z_12 switch (docs/zhao2011.md, section 9)
  sigma_j_mps3: 1000.0           # jerk: peak of the motion, 79 m/s^2 x 2 pi 2 Hz = 993 m/s^3
  max_coast: 25
  gate_sigma: 8.0                # reject triangulations of a wrong pair (docs/zhao2011.md)
compare_predictor: true          # also run without the predictor; summary has both
velocity_observer:
  enabled: true
  bandwidth_hz: 40
servo:                           # controllers/joint_servo.hpp; docs/motor-model.md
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
strips:                          # Fig. 10(b): six frames every 0.03 s from t = 1.59 s
  start_s: 1.59
  period_s: 0.03
  count: 6
