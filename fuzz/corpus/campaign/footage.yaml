name: footage
ptv: ptv
footage:
  - name: clip
    path: frames
    config: config.toml
    shape: none
    W_mm: 25
    L_mm: null
    loadcell: series.csv
    flags: "--frames 0:9 --on-bad-frame skip"
  - path: frames/
    shape: circle
    W_mm: 25
    L_mm: 10
    outcome: clog
