# The index finger flexes and relaxes, the wrist and the index's spread held still.
duration: 2.0
fps: 24
activations:
  index.flexors: [[0.0, 0.0], [0.25, 1.0], [1.5, 1.0], [2.0, 0.0]]
  mla005k: [[0.0, 0.2]]
locked: [wrist.flexion, wrist.abduction, index.mcp_abduction]
