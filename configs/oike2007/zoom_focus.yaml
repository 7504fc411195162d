# Oike et al. (2007), Sec. 6.3: a ball moving away from the cameras; the left camera runs without,
# the right camera with zoom-focus control (Fig. 12). Both start defocused. Writes image strips and
# the ball's image size and blur-circle diameter per frame for both cameras.
experiment: oike2007_zoom_focus
frame_rate: 30.0
frames: 90
strip_frames: [0, 15, 30, 45, 60, 89]

camera:
  width: 640                # 640 x 480 colour video
  height: 480
  pixel_pitch: 7.4e-6       # m, a 1/3" 640 x 480 CCD (4.8 mm / 640 = 7.5 um)
  f_number: 2.0
  exposure: 0.0166667       # s, 1/60 (field exposure of a 30 fps video camera)
  baseline: 0.30            # m, between the optical centres
  sensor:
    white_level_dn: 200.0
    gamma: 2.2              # video camera
    noise: true
    read_noise_electrons: 12.0

render:
  quality: fast             # reference | fast (docs/renderer.md, "Fast mode"); sub-samples: reference only
  max_subsamples: 8
  subsample_pixels: 2.0

ptu:
  servo_time_constant: 0.03 # s
  max_speed: 5.2            # rad/s (300 deg/s)
  max_acceleration: 30.0    # rad/s^2
  latency: 0.02             # s, command latency (serial link + controller cycle)
  delay_step: 0.0033333333333333335  # s, 1/300: the delay line's grid holds every 30 Hz instant

zoom:
  min_focal_length: 0.0059  # m, 5.9 mm
  max_focal_length: 0.059   # m, 59 mm (10x)
  time_constant: 0.05
  max_rate: 0.027           # m/s: the whole range in 2 s
  initial_focal_length: 0.012

focus:
  near_distance: 0.8
  far_distance: 50.0
  time_constant: 0.05
  max_rate: 2.0
  initial_position: 0.9146  # defocused in the first frame: in focus at 8 m, the ball is at 2 m

pid:
  pan: {kp: 1.0, ki: 0.29, kd: 0.5}   # docs/oike2007.md, "PID gains: the design"
  tilt: {kp: 1.0, ki: 0.29, kd: 0.5}

tracker:
  non_target_centres: 16
  mass_percent: 99.0
  position_scale: 16.0

initialisation:
  box_scale: 0.9
  target_centres: 3

zoom_focus:
  zoom_control: [false, true]
  focus_control: [false, true]
  focus_table:                      # from configs/oike2007/focus_calibration.yaml (the pre-experiment)
    distances: [1, 1.5, 2, 2.5, 3, 3.5, 4, 5, 6, 7, 8, 10, 12, 15, 20]
    positions: [0.203252, 0.474255, 0.609756, 0.691057, 0.745257, 0.783972, 0.813008, 0.853659, 0.880759, 0.900116, 0.914634, 0.934959, 0.948509, 0.962060, 0.975610]

scene:
  target:
    pattern: solid
    semi_axes: [0.06, 0.06, 0.06]   # m: a ball of 12 cm diameter
    hsv: [50.0, 0.9, 0.9]           # yellow
  trajectory:
    kind: linear
    start: [0.0, -0.1, 2.0]         # m
    velocity: [0.1, 0.0, 1.2]       # m/s: away from the cameras, 2 m -> 5.6 m in 3 s
  background:
    distance: 9.0
    width: 14.0
    height: 10.0
    texel: 0.008
    min_patch: 0.1
    max_patch: 0.8
    patches: 1500
    excluded_hue_deg: 50.0
    excluded_half_width_deg: 30.0
    seed: 5
