# The paper's PD, eqs. (27)-(28): kp [1/m], kd [s/m], tf [s]; dt [s] the control step (>= 100 Hz:
# the law is continuous), u_max the bound on |u_p|.
kind: pd
kp: 5.86
kd: 5.46
tf: 0.03
dt: 0.01
u_max: 10.0
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
