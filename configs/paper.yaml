# The authors' reference hyper-parameters (REDCRML code, spec section 3 "Reference hyper-parameters").
# Use with any preset:  python train.py --config configs/paper.yaml --algo redcrl --scenario lrgde_paper
# (lrgde_default with the paper's reward: its shaping discount 0.9 matches gamma below).
# On a 2-core CPU one update of these networks takes ~0.5 s (bench/agent.py), so the project's defaults
# (redcrl_jsbsim/agent/config.py) are CPU-sized instead; this file is for a GPU or a lot of patience.
episodes: 1100
history_len: 15            # N_o, best in the paper's Fig. 10 (MLP presets act on the current step only)
hidden: [256, 256, 256, 256]
lstm_hidden: 128
actor_lstm_layers: 4       # the authors' Bi-LSTM over the relative observations has 4 layers in the actor and the
critic_lstm_layers: 4      # critics; their separate 2-layer LSTM over the action history is not built here: this
                           # project's BLPN feeds the previous action into the same Bi-LSTM (docs/paper-differences.md)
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
priority_exponent: 0.3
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
update_every: 100          # the authors' code learns every 100 decisions (learn_eps=100)
max_grad_norm: 0.0         # the authors clip by value, not by norm:
grad_clip_value: 100.0     # clip_grad_value_(..., 100)
noise_reset_every: 200     # the authors restart the noise at sigma_0 every 200 episodes (noise_eps=200)
preact_penalty: 0.0         # not in the authors' code
