# LQI with measured-heave feedforward (docs/controllers.md): state weights on x_p, dp [MPa],
# zdot_w [m/s], eps [m], its integral [m s]; r_u on u_p; t_t [s] anti-windup time.
kind: lqi
q_xp: 0.0
q_dp: 0.0
q_v: 1.0
q_e: 1.0e5
q_i: 1.0e4
r_u: 1.0
t_t: 0.5
dt: 0.01
u_max: 10.0
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
