name: anchors
common: &common
  discharge.max_time_s: 2.0
dem:
  scene: scene.toml
  set:
    <<: *common
    seed: 3
  grid:
    obstacle.shape: [none, triangle, inverted_triangle]
