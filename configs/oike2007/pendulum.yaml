# Oike et al. (2007), Sec. 6.1: the comparative experiment. Methods 1, 2 and 3 run on the same
# pendulum release (a doll about 4 m from the cameras) for 120 frames at 30 fps.
# `saccade simulate configs/oike2007/pendulum.yaml` writes Table 1, Table 2, Fig. 10 and Fig. 9
# strips. Every value the paper does not state is explained in docs/oike2007.md.
experiment: oike2007_pendulum
methods: [1, 2, 3]
frame_rate: 30.0            # Sec. 1.2: 30 fps
frames: 120                 # Sec. 6.1: 120 frames
strip_frames: [0, 20, 40, 60, 80, 100]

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
  threads: 2                # both cameras of an instant side by side, each frame's rows over 2 threads:
                            # the same run bit for bit for any count (docs/renderer.md, "Threads")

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
  initial_position: 0.8130  # in focus at 4 m: p = (1/0.8 - 1/4) / (1/0.8 - 1/50)

pid:
  pan: {kp: 1.0, ki: 0.29, kd: 0.5}   # docs/oike2007.md, "PID gains: the design"
  tilt: {kp: 1.0, ki: 0.29, kd: 0.5}

tracker:
  non_target_centres: 16          # m, contour samples (eq. 2)
  mass_percent: 99.0
  position_scale: 16.0
  # Non-target sampling. The paper samples only on the ellipse contour, which is what the
  # defaults (keys omitted) give: contour_sample_spacing_px 0 (default) takes exactly m contour
  # samples (> 0: one per that many px of contour, up to max_non_target_centres, default 64);
  # interior_sectors 0 (default) adds no interior centres.
  contour_sample_spacing_px: 0.0
  # Extension beyond the paper (docs/oike2007.md, "Why the head was lost, and what fixed it"):
  # the mean feature of the last frame's non-target pixels in each of 16 sectors of the ellipse
  # (sectors with at least interior_min_pixels, default 10) is a further non-target centre, for
  # background inside the ellipse that no contour sample represents. 0 = the paper.
  interior_sectors: 16
  interior_min_pixels: 10

initialisation:
  box_scale: 0.9
  target_centres: 3

scene:
  target:
    pattern: doll
    semi_axes: [0.08, 0.15, 0.06]   # m: a doll about 16 cm wide and 30 cm tall
  trajectory:
    kind: pendulum
    pivot: [0.0, -1.7, 4.0]         # m: 1.7 m above the cameras' height, 4 m in front
    length: 1.5                     # m
    theta0: 0.45                    # rad, released from rest at the same angle for every method
    swing_direction: [1.0, 0.0, 0.0]
  background:
    distance: 6.0
    width: 14.0
    height: 10.0
    texel: 0.006
    min_patch: 0.1
    max_patch: 0.8
    patches: 1500
    seed: 7
