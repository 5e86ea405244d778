# PPO for the load-control env, in rl-baselines3-zoo's format (one entry per env id).
# Also usable as: python -m rl_zoo3.train --algo ppo --env wec_gym/WaveToWire-v1 \
#   --gym-packages wec_gym -conf training/hyperparams/ppo.yml
# gamma 0.9: the gain from modulating the resistance shows within half a wave period.
# env_kwargs: the task of the shipped policies; sim_dt 4 ms is the training plant
# (docs/training_time_step.md), held-out evaluations and the benchmark run on 1 ms.
wec_gym/WaveToWire-v1:
  env_kwargs:
    ctrl_dt: 0.5
    sim_dt: 0.004
    observations: [eta, velocity, dc_voltage, position, resistance]
  n_timesteps: !!float 3e5
  policy: 'MlpPolicy'
  n_envs: 8
  normalize: true
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 0.9
  gae_lambda: 0.95
  learning_rate: !!float 3e-4
  ent_coef: 0.0
  clip_range: 0.2
  policy_kwargs: "dict(net_arch=[64, 64])"

wec_gym/WaveToWireScatter-v1:
  env_kwargs:
    ctrl_dt: 0.5
    sim_dt: 0.004
    observations: [eta, velocity, dc_voltage, position, resistance]
  n_timesteps: !!float 5e5
  policy: 'MlpPolicy'
  n_envs: 8
  normalize: true
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 0.9
  gae_lambda: 0.95
  learning_rate: !!float 3e-4
  ent_coef: 0.0
  clip_range: 0.2
  policy_kwargs: "dict(net_arch=[64, 64])"
