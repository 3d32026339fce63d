# Index, thumb and wrist flexors: the scene whose 24 fps telemetry is recorded beside it as
# it was before the physics step was fixed at 1/144 s (tests/robustness.rs).
duration: 4.0
fps: 24
activations:
  index.flexors: [[0.0, 0.0], [0.5, 1.0]]
  thumb.flexors: [[0.0, 1.0]]
  wrist.flexors: [[0.0, 0.0], [1.0, 0.5], [2.0, 1.0], [3.0, 0.2]]
