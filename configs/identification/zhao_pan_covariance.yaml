# Covariance of the motor parameters identified by `saccade identify motor` from 'out/motor_chirp/log.csv'
# (docs/motor-identification.md, section 5): the Ceres covariance of log p at the solution, mapped
# to p by the delta method, Cov(p_a, p_b) = p_a p_b Cov(log p_a, log p_b). Read by
# verification::load_parameter_covariance (`monte_carlo: covariance:` of a verify config). It holds the
# noise of this log only, not the mismatch between the model and the motor. SI units: inertia [kg*m^2] viscous_friction [N*m*s/rad] coulomb_friction [N*m] torque_constant [N*m/A] resistance [ohm] inductance [H].
# inertia is the total output-side inertia J = N^2 J_m + J_L.
description: "identified from out/motor_chirp/log.csv"
parameters: [inertia, viscous_friction, coulomb_friction, torque_constant, resistance, inductance]
mean: [0.00091588117163163806, 0.0010252953300607852, 0.0200108513939227, 0.019997328055026856, 3.9991072994764245, 0.00029949571420205323]
covariance: [1.4391066412936371e-12, -3.5582135072693317e-11, 2.9734329835646756e-11, 2.9727915295754312e-12, -5.6352269599794933e-09, -1.0213762831869917e-11,
             -3.5582135072693317e-11, 3.200109605263887e-09, -7.7565233574548419e-10, -2.5718288380642425e-10, 1.0274312257902953e-07, 1.9546689763363375e-10,
             2.9734329835646756e-11, -7.7565233574548419e-10, 6.8806359917324457e-10, 6.1461028017165212e-11, -1.1987929992850982e-07, -2.1169974916109646e-10,
             2.9727915295754312e-12, -2.5718288380642425e-10, 6.1461028017165212e-11, 2.0924715120000075e-11, -8.6710884416284405e-09, -1.6432412070540675e-11,
             -5.6352269599794933e-09, 1.0274312257902953e-07, -1.1987929992850982e-07, -8.6710884416284405e-09, 2.3276024083791848e-05, 4.1600563140336749e-08,
             -1.0213762831869917e-11, 1.9546689763363375e-10, -2.1169974916109646e-10, -1.6432412070540675e-11, 4.1600563140336749e-08, 9.7611984626098933e-11]
