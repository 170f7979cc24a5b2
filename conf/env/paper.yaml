# Environment (paper section 4). dt: control step [s]; n_substeps: winch sub-steps per step.
# u_max = 10 follows the paper's code (the text gives no bound).
# initial_state: paper (the uniform ranges of section 4) | zero (the paper's code) | equilibrium
# (at rest with the holding pressure). heave_rate: analytic (the true rate at t_k, default) |
# forward_difference (as the paper's code observed it: half a step of future).
# kernel: auto (numba on CPU, else torch) | numba (one compiled loop per step, CPU) | torch.
# reward: paper (eq. 26, the default) | squared (-(e / reward_scale)^2 of the compensated motion e:
# ranks policies as the compensation % does; docs/environment.md). observe_drive: append the drive's
# swash angle x_p / x_p_max and rope speed zdot_w / v_max (v_max 1.125 m/s) to the observation;
# observe_pressure: the load pressure dp / dp_hold - 1 (dp_hold: the design payload's holding pressure).
dt: 0.1
n_substeps: 10
u_max: 10.0
episode_steps: 3000
initial_state: paper
heave_rate: analytic
kernel: auto
reward: paper
reward_scale: 0.05
observe_drive: false
observe_pressure: false
