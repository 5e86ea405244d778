# SAC for the load-control env, in rl-baselines3-zoo's format. A small network and one
# gradient step per 8 env steps keep it affordable on a CPU.
# env_kwargs: the task of the shipped policies; sim_dt 4 ms is the training plant
# (docs/training_time_step.md), held-out evaluations and the benchmark run on 1 ms.
wec_gym/WaveToWire-v1:
  env_kwargs:
    ctrl_dt: 0.5
    sim_dt: 0.004
    observations: [eta, velocity, dc_voltage, position, resistance]
  n_timesteps: !!float 5e4
  policy: 'MlpPolicy'
  n_envs: 1
  normalize: true
  gamma: 0.9
  learning_rate: !!float 3e-4
  buffer_size: 100000
  batch_size: 256
  learning_starts: 2000
  train_freq: 8
  gradient_steps: 1
  tau: 0.02
  ent_coef: 'auto'
  policy_kwargs: "dict(net_arch=[64, 64])"
