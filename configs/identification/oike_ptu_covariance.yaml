# The PTU velocity unit of Oike et al.'s cameras (model/plants/ptu_velocity_unit.hpp), the two
# parameters of its linearised loop: the velocity servo's time constant and the command latency.
# The paper states neither; configs/oike2007/*.yaml use 30 ms and 20 ms (docs/oike2007.md).
# No PTU identification exists in the repo yet (the motor identification, saccade identify motor,
# fits a DC motor axis, not a velocity-commanded unit), so this is the uncertainty of those
# chosen values: one standard deviation of 20 % each, uncorrelated. An identification of the
# unit (a velocity-step log: delay and first-order lag with their Ceres covariance) would
# replace it in the same format (verification/monte_carlo.hpp). Not done yet (issue 14, item 5),
# for want of: a velocity-step experiment of the PTU model or its simulated device writing a
# log (t, velocity command, measured rate), as motor_excitation does for the DC axis; a
# latency model Ceres can differentiate (the unit's latency is a delay line of whole 1/300 s
# steps, so the fit needs a continuous delay of the held command, or a search over the step
# count with the lag fitted at each); and steps small enough that the 30 rad/s^2 acceleration
# limit stays inactive (|step| < a_max tau = 0.9 rad/s), or the limit in the fitted model.
description: "Oike PTU velocity unit: servo time constant and command latency, estimates (20 % 1 sd)"
parameters: [servo_time_constant, latency]
mean: [0.03, 0.02]
covariance: [3.6e-5, 0.0,
             0.0,    1.6e-5]
