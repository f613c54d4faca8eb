name: adaptive
dem:
  scene: scene.toml
  grid:
    obstacle.shape: [bar]
    obstacle.height_mm: [10]
    exit.width_mm: [20, 25]
  set: {discharge.max_time_s: 1.0, fill.max_time: 20.0}
  min_runs: 2
  max_runs: 4
  seed_step: 2
  ci_width: 0.5
