# Oike et al. 2007, Sec. 6.3 (Fig. 12) in the fixed-rate loop at 30 Hz against two SIMULATED
# Sony VISCA PTZ cameras, each both the pan-tilt unit and the zoom-focus unit of its camera,
# through the real VISCA driver (RS-232 framing over termios on a pseudo-terminal:
# devsim+visca:; use devsim+visca-ip: for VISCA over IP on loopback UDP). The scene is
# configs/oike2007/zoom_focus.yaml: a ball moving away from 2 m; the left camera runs without,
# the right camera with zoom-focus control; both start defocused (in focus at 8 m). The zoom
# and focus commands of the controller's zf blocks go to the cameras' lenses, the measured focal
# length back to the tracker, and the sim: cameras render with the simulated lenses' focal
# length and focus. summary.json's size_px / blur_px (Fig. 12, the keys `saccade simulate
# configs/oike2007/zoom_focus.yaml` writes) hold the ball's image size and blur per camera from
# the world's truth, lens_truth the true lens and distance behind them.
#   saccade run configs/hw/oike2007_visca_sim.yaml --clock lockstep --out out/oike2007_visca_sim
# --clock lockstep: the cameras' motion models (zoom, focus, pan-tilt) move on the world clock,
# and the run is a deterministic function of this file; without it (the wall clock) the
# simulators integrate in real time and the result depends on the machine's load
# (docs/oike-hardware-run.md, "Zoom and focus").
# Schema: systems/runs/oike2007_run.cpp, systems/runs/oike_zoom_focus.hpp.
run: oike2007
duration_s: 3.0                            # the scene's 90 frames
system: ../oike2007/zoom_focus.yaml        # camera geometry, tracker, PID, zoom/focus control, lens
method: 3
cameras:
  - {name: left, uri: "sim:left"}
  - {name: right, uri: "sim:right"}
camera_set:
  policy: reuse_last
  max_stale_cycles: 0
  first_frame_timeout_s: 10.0
  align_s: 0.015                           # wall clock: read 15 ms after the frames' stamps, time
                                           # to render them (docs/fixed-rate-loop.md, Frame alignment)
pan_tilt:
  left: "devsim+visca:left?timeout_ms=500"
  right: "devsim+visca:right?timeout_ms=500"
zoom_focus:                                # the same cameras' lenses
  left: "devsim+visca:left?timeout_ms=500"
  right: "devsim+visca:right?timeout_ms=500"
  lens_map: ../oike2007/lens_map_identified.yaml   # `saccade identify focus` (docs/focus-identification.md)
world:
  scene: ../oike2007/zoom_focus.yaml
  cameras:
    - {name: left, camera: left, platform: ptu_left, lens: lens_left}
    - {name: right, camera: right, platform: ptu_right, lens: lens_right}
status_line: true
loop:
  period: 0.03333333333333333              # 30 Hz (Oike et al. Sec. 1.2)
  overrun: skip
  watchdog:
    timeout: 0.5
safety:
  limit_action: clamp
  stale_timeout_s: 0.5
  pan:
    min_rad: -1.2
    max_rad: 1.2
    max_velocity_rad_s: 1.5                # below the VISCA head's fastest code (300 deg/s pan)
    max_acceleration_rad_s2: 10.0
  tilt:
    min_rad: -0.5
    max_rad: 0.5
    max_velocity_rad_s: 1.5                # below 125 deg/s (tilt)
    max_acceleration_rad_s2: 10.0
