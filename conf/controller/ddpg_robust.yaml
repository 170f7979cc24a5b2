# The DDPG policy shipped for plants that differ from the design model (ahc/data/policies/ddpg_robust): it observes
# the drive (swash angle, rope speed) and the load pressure beside the measurements, was trained on payloads drawn
# from 250 kg to 10 t (ahc/data/policies/ddpg_robust/init), then fine-tuned with the swash time constant (0.5-2 s) and
# the drive latency (0-0.1 s) drawn too, selected on the worst of its validation plants over every sea (six of a
# Latin hypercube and each range's ends; docs/robustness.md); runs at its own control step (0.1 s, 10 sub-steps).
kind: policy
path: builtin:ddpg_robust
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
