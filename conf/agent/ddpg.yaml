# DDPG as in the paper's section 4: networks (critic: paper | paper_code), Adam learning rates,
# soft target rate tau, discount gamma, batch, replay size, Ornstein-Uhlenbeck exploration on u_p;
# features: paper (the observation [z_w - r, zdot_w - rdot, z_winch, zdot_winch] as it is) or error
# (z_w, zdot_w replaced by the compensated motion and its rate); obs_scale divides the 4 features (1 = none);
# actor_bias: false gives a bias-free (positively homogeneous) actor; actor_out_init: the output layer's
# initial range (+-, e.g. DDPG's 3e-3; null: PyTorch's default); actor_hidden: its hidden widths; actor_skip: a
# linear path from the features beside the MLP (DDPG and TD3); history: observation frames the networks
# see (TorchRL's CatFrames, oldest first; 1 = the current one, the paper); history_inputs: all | heave | rope, what
# the older frames carry (heave: the MRU's heave and rate only, a memory outside the loop; rope: the rope's z_w - r
# and its rate only, a memory inside it); base: null, or a classical
# law (pd | feedforward | lqi | sliding_mode) whose command the actor corrects (a residual policy);
# actor_warmup: gradient updates in which only the critic learns; init_policy: null or a policy folder
# (builtin:<name> or a path) whose actor the training starts from (fine-tuning); critic_plant: the critic also takes each episode's drawn plant (DDPG, train_plant random; the actor does not).
kind: ddpg
critic: paper
actor_lr: 1.0e-3
critic_lr: 2.0e-3
tau: 0.005
gamma: 0.998
batch_size: 128
buffer_size: 50000
ou_theta: 0.15
ou_sigma: 0.0005
expl_sigma: 0.1
features: paper
obs_scale: [1.0, 1.0, 1.0, 1.0]
actor_bias: true
actor_out_init: null
actor_hidden: [256, 256]
actor_skip: false
history: 1
history_inputs: all
policy_noise: 0.2
noise_clip: 0.5
policy_delay: 2
alpha_init: 1.0
alpha_lr: 3.0e-4
base: null
actor_warmup: 0
init_policy: null
critic_plant: false
