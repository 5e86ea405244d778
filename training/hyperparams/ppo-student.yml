# Teacher and student (training/imitation.py): a residual PPO policy (agents/residual.py)
# that sees the env's observation, the law's features and a forecast of the elevation
# 0.5-3 s ahead (AR(40) on the elevation observed so far), cloned from the clairvoyant
# preview (behaviour cloning, then two DAgger rounds), then trained on the reward. The
# correction may span the whole action range (scale 2). Usage:
#   wec-gym train --algo ppo --conf-file training/hyperparams/ppo-student.yml ...
wec_gym/WaveToWire-v1:
  env_kwargs:
    ctrl_dt: 0.5
    sim_dt: 0.004
    observations: [eta, velocity, dc_voltage, position, resistance]
  residual:
    base: wave-by-wave
    scale: 2.0
    forecast: {steps: 6, order: 40}
  imitation:
    teacher: {horizon: 2.0, candidates: 8}
    episodes: 40
    dagger_rounds: 2
    epochs: 30
  n_timesteps: !!float 1e5
  policy: 'MlpPolicy'
  n_envs: 8
  normalize: true
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 0.9
  gae_lambda: 0.95
  learning_rate: !!float 1e-4
  ent_coef: 0.0
  clip_range: 0.1
  policy_kwargs: "dict(net_arch=[128, 128], log_std_init=-1.5)"

wec_gym/WaveToWireScatter-v1:
  env_kwargs:
    ctrl_dt: 0.5
    sim_dt: 0.004
    observations: [eta, velocity, dc_voltage, position, resistance]
    # the residual generalist's scatter (ppo-residual.yml): Tp 4-12 s, Pierson-Moskowitz
    # and JONSWAP (gamma 3.3), Hs 0.5-3 m below a significant steepness of 1/20
    sea_state:
      type: SeaStateDistribution
      sea_states:
        - {type: SeaState, Hs: 0.5, Tp: 4.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 1.0, Tp: 4.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 0.5, Tp: 5.5, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 1.0, Tp: 5.5, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 2.0, Tp: 5.5, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 0.5, Tp: 7.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 1.0, Tp: 7.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 2.0, Tp: 7.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 3.0, Tp: 7.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 0.5, Tp: 8.5, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 1.0, Tp: 8.5, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 2.0, Tp: 8.5, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 3.0, Tp: 8.5, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 0.5, Tp: 10.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 1.0, Tp: 10.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 2.0, Tp: 10.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 3.0, Tp: 10.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 0.5, Tp: 12.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 1.0, Tp: 12.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 2.0, Tp: 12.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 3.0, Tp: 12.0, spectrum: pierson-moskowitz}
        - {type: SeaState, Hs: 0.5, Tp: 4.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 1.0, Tp: 4.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 0.5, Tp: 5.5, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 1.0, Tp: 5.5, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 2.0, Tp: 5.5, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 0.5, Tp: 7.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 1.0, Tp: 7.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 2.0, Tp: 7.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 3.0, Tp: 7.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 0.5, Tp: 8.5, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 1.0, Tp: 8.5, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 2.0, Tp: 8.5, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 3.0, Tp: 8.5, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 0.5, Tp: 10.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 1.0, Tp: 10.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 2.0, Tp: 10.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 3.0, Tp: 10.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 0.5, Tp: 12.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 1.0, Tp: 12.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 2.0, Tp: 12.0, spectrum: jonswap, gamma: 3.3}
        - {type: SeaState, Hs: 3.0, Tp: 12.0, spectrum: jonswap, gamma: 3.3}
  residual:
    base: wave-by-wave-estimated
    scale: 2.0
    min_window: 30.0
    update_every: 10.0
    forecast: {steps: 6, order: 40}
  imitation:
    teacher: {horizon: 2.0, candidates: 8}
    episodes: 28
    dagger_rounds: 2
    epochs: 30
  reward_per_sea_state: true
  # reward fine-tuning lowers the clone's validation score on this scatter (seed 0: 1.0701 at
  # the clone, 1.0611 after 100k steps), so the budget is a short one; the best checkpoint
  # by validation is kept either way
  n_timesteps: !!float 2e4
  policy: 'MlpPolicy'
  n_envs: 8
  normalize: true
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 0.9
  gae_lambda: 0.95
  learning_rate: !!float 1e-4
  ent_coef: 0.0
  clip_range: 0.1
  policy_kwargs: "dict(net_arch=[128, 128], log_std_init=-1.5)"
