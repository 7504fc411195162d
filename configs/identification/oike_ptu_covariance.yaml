# The PTU velocity unit of Oike et al.'s cameras (model/plants/ptu_velocity_unit.hpp), the two
# parameters of its linearised loop: the velocity servo's time constant and the command latency.
# The paper states neither; configs/oike2007/*.yaml use 30 ms and 20 ms (docs/oike2007.md).
# No PTU identification exists in the repo yet (the motor identification, saccade identify motor,
# fits a DC motor axis, not a velocity-commanded unit), so this is the uncertainty of those
# chosen values: one standard deviation of 20 % each, uncorrelated. An identification of the
# unit (a velocity-step log: delay and first-order lag with their Ceres covariance) would
# replace it in the same format (verification/monte_carlo.hpp).
description: "Oike PTU velocity unit: servo time constant and command latency, estimates (20 % 1 sd)"
parameters: [servo_time_constant, latency]
mean: [0.03, 0.02]
covariance: [3.6e-5, 0.0,
             0.0,    1.6e-5]
