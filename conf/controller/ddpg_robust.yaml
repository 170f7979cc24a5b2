# The DDPG policy shipped for plants that differ from the design model (ahc/data/policies/ddpg_robust): the
# setting of `ddpg` trained on payloads drawn from 250 kg to 10 t per episode (ahc-train train_plant=robust with
# only `m` kept, 120,000 frames) and selected on the worst of six stratified validation plants
# (validation.plants=6; docs/robustness.md); runs at its own control step (0.1 s, 10 sub-steps).
kind: policy
path: builtin:ddpg_robust
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
