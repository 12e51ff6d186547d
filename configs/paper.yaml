# The authors' reference hyper-parameters (REDCRML code, spec section 3 "Reference hyper-parameters").
# Use with any preset:  python train.py --config configs/paper.yaml --algo redcrl --scenario lrgde_paper
# (lrgde_default with the paper's reward: its shaping discount 0.9 matches gamma below).
# On a 2-core CPU one update of these networks takes ~0.5 s (bench/agent.py), so the project's defaults
# (redcrl_jsbsim/agent/config.py) are CPU-sized instead; this file is for a GPU or a lot of patience.
episodes: 1100
history_len: 15            # N_o, best in the paper's Fig. 10 (MLP presets act on the current step only)
hidden: [256, 256, 256, 256]
lstm_hidden: 128
actor_lstm_layers: 2
critic_lstm_layers: 4
o1_hidden: 128             # not given by the authors
lr_actor: 1.0e-5
lr_critic: 1.0e-4
optimizer: adamw
amsgrad: true
weight_decay: 0.01
gamma: 0.9
tau: 0.01
n_step: 1                  # one-step TD targets, as published
policy_delay: 2
target_noise: 0.1
target_noise_clip: 0.2
batch_size: 512
buffer_size: 100000
alpha: 0.3
beta0: 0.1
beta_increment: 1.0e-4
mfte_weights: [0.3333333333333333, 0.3333333333333333, 0.3333333333333333]
mfte_k1: 1.0
mfte_k2: 1.0
mfte_lambda: 0.5
noise: adaptive_gaussian
noise_sigma: 1.0
noise_sigma_min: 0.01
noise_decay: 1.001
update_every: 1            # Algorithm 3's k is not given by the authors
max_grad_norm: 0.0         # the authors do not clip gradients
preact_penalty: 0.0         # not in the authors' code
