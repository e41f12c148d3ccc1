# Root config of obstacle_phase. Compose with Hydra overrides, e.g.
#   snakemake -c2 all --config 'overrides=["noise.sigma_deg_step=0.05", "seed=1"]'
#   python workflow/scripts/angles.py angles.gap_fill_max_frames=10
# Whole-run presets live in experiment/ (quick: the full DAG in minutes; paper: the paper's settings).
defaults:
  - base_config
  - data: synthetic
  - synth: default
  - angles: default
  - segment: default
  - phase: default
  - model: default
  - train: default
  - ga: default
  - paper: default
  - rate: default
  - noise: default
  - real: default
  - awinda: default
  - plot: default
  - _self_
  - experiment: null

seed: 0
