# rotation.yaml with the calibration error drawn from an `identify cameras` report (issue 13 item 1,
# docs/imperfections.md, "The calibration error drawn from an identify cameras report"): the
# controller holds the report's calibration (calibration/head_calibration_report.json, the one
# rotation_realistic.yaml's chessboard calibration of its true head writes), the world renders
# through one rig drawn from the report's joint parameter covariance (seed 1). Camera 1's pose on
# the platform is the report's gauge and stays nominal in both.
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

world:
  imperfections:
    seed: 1
    calibration:
      model: report                                     # the controller: the report's calibration
      report: calibration/head_calibration_report.json  # an `identify cameras` report with parameter_covariance
      scale: 1.0                                        # the draw's deviation times this
