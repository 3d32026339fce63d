# A grip and release, keyed by muscle: every finger and thumb flexor ramps up and holds, then
# the flexors let go and the extensors open the hand. The wrist is locked (a real grip holds
# it with co-contraction; here the flexors would otherwise pull it over), and so are the
# fingers' spread and the thumb's base, which no keyed muscle drives.
duration: 3.0
camera: three-quarter
activations:
  thumb.flexors: [[0.0, 0.0], [0.6, 0.7], [1.6, 0.7], [1.9, 0.0]]
  index.flexors: [[0.0, 0.0], [0.6, 0.8], [1.6, 0.8], [1.9, 0.0]]
  middle.flexors: [[0.0, 0.0], [0.6, 0.8], [1.6, 0.8], [1.9, 0.0]]
  ring.flexors: [[0.0, 0.0], [0.6, 0.8], [1.6, 0.8], [1.9, 0.0]]
  little.flexors: [[0.0, 0.0], [0.6, 0.8], [1.6, 0.8], [1.9, 0.0]]
  index.extensors: [[0.0, 0.0], [1.9, 0.0], [2.3, 0.6], [3.0, 0.0]]
  middle.extensors: [[0.0, 0.0], [1.9, 0.0], [2.3, 0.6], [3.0, 0.0]]
  ring.extensors: [[0.0, 0.0], [1.9, 0.0], [2.3, 0.6], [3.0, 0.0]]
  little.extensors: [[0.0, 0.0], [1.9, 0.0], [2.3, 0.6], [3.0, 0.0]]
  thumb.extensors: [[0.0, 0.0], [1.9, 0.0], [2.3, 0.6], [3.0, 0.0]]
locked: [wrist.flexion, wrist.abduction, thumb.cmc_flexion, thumb.cmc_abduction, index.mcp_abduction, middle.mcp_abduction, ring.mcp_abduction, little.mcp_abduction]
