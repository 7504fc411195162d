# Oike et al. (2007), Sec. 6.2: tracking a human head walking straight from right to left past the
# cameras, closest at frame 80. Writes Table 3 (horizontal inter-frame position error per camera).
# Values the paper does not state: docs/oike2007.md.
experiment: oike2007_head
method: 3
frame_rate: 30.0
frames: 120
strip_frames: [0, 40, 80, 119]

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
  # Only clear non-target pixels, d_T / (d_N + d_T) >= 0.6, feed the interior centres (0.5, the
  # default: every one), so the head's own shade cannot become a background centre when the
  # camera's gain changes fast (docs/oike2007.md, "Illumination: the fix").
  interior_min_reliability: 0.6

initialisation:
  box_scale: 0.9
  target_centres: 3

scene:
  target:
    pattern: head
    semi_axes: [0.08, 0.11, 0.10]   # m: a head 16 cm wide, 22 cm tall
  trajectory:
    kind: linear
    start: [2.6667, -0.1, 2.5]      # m: 2.67 m to the right, 2.5 m in front
    velocity: [-1.0, 0.0, 0.0]      # m/s, walking speed: x = 0 (closest) at t = 2.667 s = frame 80
    bob_amplitude: 0.02             # m, vertical bob of the gait
    bob_frequency: 2.0              # Hz, two steps per second
  # An indoor wall 6 m behind the walker: a grey wall (the Mondrian's ground) with 250
  # furniture-scale surfaces (doors, cabinets, panels, posters: 0.3-2.0 m), about 5 per
  # field-of-view area. Until 2026-12-13 this was the dense Mondrian of
  # head_dense_background.yaml (2000 patches of 0.15-1.0 m, about 40 per field-of-view area);
  # docs/oike2007.md explains the change and reports the tracker on both.
  background:
    distance: 6.0
    width: 20.0
    height: 10.0
    texel: 0.01
    min_patch: 0.3
    max_patch: 2.0
    patches: 250
    seed: 11
