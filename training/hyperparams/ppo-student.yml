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
