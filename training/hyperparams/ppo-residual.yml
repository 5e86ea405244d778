# Residual PPO (agents/residual.py): the policy corrects a wave-by-wave law's action by at
# most `scale` action units; an untrained policy (mean 0, log_std_init -1.5: std 0.22)
# acts as the law. Usage:
#   wec-gym train --algo ppo --conf-file training/hyperparams/ppo-residual.yml ...
# WaveToWire-v1: the told law tuned for the training sea (tuned when training starts, on
#   the validated 1 ms plant, wave seeds 0 and 1, as the benchmark tunes its own).
# WaveToWireScatter-v1: the blind law (sea state estimated from the observed elevation).
wec_gym/WaveToWire-v1:
  env_kwargs:
    ctrl_dt: 0.5
    sim_dt: 0.004
    observations: [eta, velocity, dc_voltage, position, resistance]
  residual:
    base: wave-by-wave
    scale: 0.5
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
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.5)"

wec_gym/WaveToWireScatter-v1:
  env_kwargs:
    ctrl_dt: 0.5
    sim_dt: 0.004
    observations: [eta, velocity, dc_voltage, position, resistance]
    # wider than the registered scatter: Tp 4-12 s, Pierson-Moskowitz and JONSWAP
    # (gamma 3.3), Hs 0.5-3 m wherever the significant steepness Hs / L_p stays
    # below 1/20 (L_p = g Tp^2 / (2 pi), deep water)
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
    scale: 0.5
    # the first estimate after 30 s, then every 10 s (the blind law's defaults, 120 s and
    # 30 s, score lower on every full-suite sea state: 2 wave seeds, 600 s episodes)
    min_window: 30.0
    update_every: 10.0
  # each reward divided by Hs^2, so that small seas weigh as large ones do
  reward_per_sea_state: true
  n_timesteps: !!float 1e6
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
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.5)"
