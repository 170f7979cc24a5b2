# DAgger from the MPC with its preview predicted from the measured heave (docs/training.md, "Imitating the
# MPC"): the actor is fitted to the MPC's commands in the states it visits, before the RL updates start.
# The teacher is the controller group's mpc_predicted at a looser QP tolerance (eps 1e-5: 3x faster per label,
# within 0.06 points of eps 1e-6 on 600 s beam seas).
defaults:
  - /controller@teacher: mpc_predicted
  - _self_
kind: dagger
teacher:
  eps: 1.0e-5
  qp: per_run     # one QP per history: 2-3x faster labels, each solved to its own sea's scale
iterations: 1     # the first follows the teacher (behaviour cloning), any later the actor (DAgger)
records: 16       # the first 16 training-pool histories ...
duration: 1000.0  # ... their first 1000 s each: 160,000 labels an iteration
privileged_s: 0.0 # s at the start of each history over which the teacher's preview is the true future
epochs: 30
lr: 1.0e-3
batch_size: 256
workers: 1        # processes the closed loops are split among (histories in blocks; 2 on a 2-core machine)
