# The gains the Oike configs used until 2026-12-20 (K_p = 0.9, K_i = 0.3, K_d = 0.05), verified on
# the same system, operating points and spec as oike2007.yaml (the `pid:` below replaces the
# system configs' gains). Before issue 14 the simulation fed the PIDs the unit's rate at the frame
# instant as v_cam and these gains had 2.39 dB; with v_cam the mean rate between exposures (as
# on hardware) they pass. docs/oike2007.md, "PID gains: the design".
# Run: saccade verify configs/verification/oike2007_previous_gains.yaml --out out/oike2007_previous_gains
system: oike2007
description: "Oike et al. PTU velocity loop (left pan), the previous gains 0.9 / 0.3 / 0.05, pendulum and head walk, 30 Hz"
system_config: ../oike2007/pendulum.yaml
operating_points:                      # where the experiments take the target (at rest there)
  - name: pendulum_bottom              # the doll at the bottom of its swing: pivot (0, -1.7, 4) + 1.5 m down
    target_position_m: [0.0, -0.2, 4.0]
  - name: pendulum_right               # the release point, theta0 = 0.45 rad: 1.5 (sin, cos) from the pivot
    target_position_m: [0.6524, -0.3493, 4.0]
  - name: pendulum_left                # the other end of the swing
    target_position_m: [-0.6524, -0.3493, 4.0]
  - name: head_start                   # head.yaml, frame 0: 2.67 m to the right, 2.5 m ahead
    system_config: ../oike2007/head.yaml
    target_position_m: [2.6667, -0.1, 2.5]
  - name: head_closest                 # frame 80: x = 0, closest to the cameras
    system_config: ../oike2007/head.yaml
    target_position_m: [0.0, -0.1, 2.5]
  - name: head_end                     # frame 119: x = 2.6667 - 1.0 m/s x 119/30 s
    system_config: ../oike2007/head.yaml
    target_position_m: [-1.3, -0.1, 2.5]
pid:
  pan: {kp: 0.9, ki: 0.3, kd: 0.05}
  tilt: {kp: 0.9, ki: 0.3, kd: 0.05}
loop_break: ptu_left_delay.u[0]        # the left unit's pan command into its PTU
step_comparison:                       # at the first operating point
  target_offset_m: 0.01                # 1 cm sideways at 4 m: 2.5 mrad of pan
  duration_s: 3.0
spec:
  stable: "== 1"
  gain_margin_db: ">= 6"               # worst over the operating points
  phase_margin_deg: ">= 45"
