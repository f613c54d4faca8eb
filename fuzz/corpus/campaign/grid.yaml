name: tiny
output: out/campaigns/tiny
ptv: ../../build/apps/ptv
dem:
  scene: scene.toml
  grid:
    obstacle.shape: [circle, bar]
    obstacle.height_mm: [10, 20]
    seed: [1]
  set: {discharge.max_time_s: 4.0}
  runs:
    - {obstacle.shape: none, seed: 1}
  threads: 1
  runtime_min: 10
  mem_mb: 500
figures:
  W_mm: 19
  pdf_L_mm: 20
beverloo: {shape: none}
