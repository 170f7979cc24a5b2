# Robust training (docs/robustness.md): each env draws its plant and delays at every reset, over the
# robustness study's default grid (conf/perturbation/). Table 2 keys in SI units, drawn log-uniformly;
# the latencies [s] uniformly, rounded to the plant sub-step; the sensor's scale uniformly. A key left out
# keeps the design model's value (`winch`) or the sensor / actuator group's. design_share: the probability
# that an episode runs the design model (and the sensor / actuator groups) instead of a draw.
kind: random
design_share: 0.0
m: [250.0, 10000.0]          # payload [kg] (nominal 1000)
K_oil: [4.5e8, 1.8e9]        # bulk modulus [Pa]: a quarter of Table 2's to Table 2's (aerated oil)
T_w: [0.5, 2.0]              # swash time constant [s] (nominal 1)
sensor_latency_s: [0.0, 0.2]
actuator_latency_s: [0.0, 0.1]
sensor_scale: [0.95, 1.05]
