# The drive (docs/robustness.md): a command issued at t_k reaches the swash plate latency_s [s] later
# (>= 0, a multiple of the plant sub-step); until the first arrives the swash is commanded to 0.
latency_s: 0.0
