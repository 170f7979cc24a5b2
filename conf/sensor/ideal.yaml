# The motion sensor (docs/robustness.md): at t_k the controller is told scale * z_winch(t_k - latency_s) and
# its rate likewise. latency_s [s] >= 0 (MRU and bus, 0-0.3 s at sea), a multiple of the plant sub-step
# (the control step / n_substeps); scale > 0 (an MRU is specified to 5 % of heave); rate_hz: the sensor's
# output rate [Hz], a whole multiple of the control rate, that the estimator reads (null: the control rate).
# The defaults: ideal.
kind: ideal
latency_s: 0.0
scale: 1.0
rate_hz: null
