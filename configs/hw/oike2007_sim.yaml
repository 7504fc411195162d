# Oike et al. 2007's binocular FV-PTZ tracker (configs/oike2007/pendulum.yaml: the Sec. 6.1
# pendulum) in the fixed-rate loop at 30 Hz against SIMULATED devices through the real driver
# path: two sim: cameras render the scene where the simulated units point, and each camera sits
# on its own FLIR/DP PTU simulated on a pseudo-terminal (devsim+ptu:) driven by the real PTU
# ASCII driver in velocity mode. Before anything starts the run points each simulated unit at
# the target's position at t = 0 and derives each tracker's first-frame box from the target's
# projection there, as the simulation does (nothing here is computed by hand). Zoom and focus
# are held at the system config's initial values: the FV-PTZ zoom/focus motors have no driver
# in hw/ (docs/oike-hardware-run.md).
#   saccade run configs/hw/oike2007_sim.yaml --duration 10 --out out/oike2007_sim
# Schema: systems/runs/oike2007_run.cpp; world: systems/runs/simulated_world_config.hpp.
run: oike2007
duration_s: 10.0
system: ../oike2007/pendulum.yaml          # camera geometry, tracker, PID gains, frame rate, zoom
method: 3                                  # Sec. 4, Method 3: relative reliability (eq. 13)
cameras:
  - {name: left, uri: "sim:left"}
  - {name: right, uri: "sim:right"}
camera_set:
  policy: reuse_last
  max_stale_cycles: 0
  first_frame_timeout_s: 10.0
  align_s: 0.015                           # wall clock: read 15 ms after the frames' stamps, time
                                           # to render them (docs/fixed-rate-loop.md, Frame alignment)
pan_tilt:                                  # accel: PA/TA programmed at start-up [rad/s^2] =
  left: "devsim+ptu:?accel=10"             # safety.*.max_acceleration_rad_s2, so the unit follows
  right: "devsim+ptu:?accel=10"            # every supervised command (factory 1.8 rad/s^2 lags it)
world:
  scene: ../oike2007/pendulum.yaml         # the same doll, pendulum, background and lenses
  cameras:
    - {name: left, camera: left, platform: ptu_left}
    - {name: right, camera: right, platform: ptu_right}
status_line: true
loop:
  period: 0.03333333333333333              # 30 Hz, the frame rate (Oike et al. Sec. 1.2)
  overrun: skip
  watchdog:
    timeout: 0.5                           # s; on a loaded machine single cycles are late
safety:
  limit_action: clamp
  stale_timeout_s: 0.5
  pan:
    min_rad: -1.2
    max_rad: 1.2
    max_velocity_rad_s: 1.5                # below the simulated PTU-D46's 1985 positions/s (1.78 rad/s)
    max_acceleration_rad_s2: 10.0
  tilt:
    min_rad: -0.5
    max_rad: 0.5
    max_velocity_rad_s: 1.5
    max_acceleration_rad_s2: 10.0
