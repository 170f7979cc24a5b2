# Feedforward of the measured heave rate through the winch's known gain + feedback (docs/controllers.md):
# k_p [1/s] position feedback, k_v [s/m] rope-speed correction, t_a [s] heave-acceleration filter.
kind: feedforward
k_p: 5.0
k_v: 10.0
t_a: 0.05
dt: 0.01
u_max: 10.0
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
