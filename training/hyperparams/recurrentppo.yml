# Recurrent PPO (sb3-contrib) for the load-control env, in rl-baselines3-zoo's format
# (rl_zoo3 calls the algorithm "ppo_lstm"): the LSTM may infer the wave's phase and the
# sea state from what it has observed.
# env_kwargs: the task of the shipped policies; sim_dt 4 ms is the training plant
# (docs/training_time_step.md), held-out evaluations and the benchmark run on 1 ms.
wec_gym/WaveToWire-v1:
  env_kwargs:
    ctrl_dt: 0.5
    sim_dt: 0.004
    observations: [eta, velocity, dc_voltage, position, resistance]
  n_timesteps: !!float 3e5
  policy: 'MlpLstmPolicy'
  n_envs: 8
  normalize: true
  n_steps: 128
  batch_size: 256
  n_epochs: 10
  gamma: 0.9
  gae_lambda: 0.95
  learning_rate: !!float 3e-4
  ent_coef: 0.0
  policy_kwargs: "dict(lstm_hidden_size=32, net_arch=[64])"
