# Sliding-mode control with a boundary layer (docs/controllers.md): lam [1/s] surface slope,
# k [m/s^2] switching gain, phi [m/s] boundary-layer width.
kind: sliding_mode
lam: 2.0
k: 1.0
phi: 0.05
dt: 0.01
u_max: 10.0
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
