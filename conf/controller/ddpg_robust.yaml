# The DDPG policy shipped for plants that differ from the design model (ahc/data/policies/ddpg_robust): it observes
# the drive (swash angle, rope speed) and the load pressure beside the measurements, 16 frames (1.6 s) of which the
# older carry the rope's z_w - r and its rate only (agent.history_inputs=rope); session 22's one-frame policy
# (ahc/data/policies/ddpg_robust/init) polished 500 + 400 + 300 steps through the env on drawn payloads, swash time
# constants and drive latencies and the four seas (polish=gradient, a quarter of the episodes on the design model;
# docs/robustness.md, "A memory of the rope"); runs at its own control step (0.1 s, 10 sub-steps).
kind: policy
path: builtin:ddpg_robust
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
