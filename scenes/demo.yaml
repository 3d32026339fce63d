# A two-second demo clip: the hand makes a loose fist and opens again while the camera swings
# from the thumb side to the back of the hand. Keyed by muscle, finger after finger; the
# controller holds the forearm and the wrist level with the muscles the scene leaves unkeyed,
# and the fingers' spread and the thumb's base are locked (the keyed flexors, lumbricals among
# them, would pull the fingers together and the thumb across, which nothing here keys against).
duration: 2.0
fps: 24
resolution: [1280, 720]
msaa: 4
background: "#1e2228"
activations:
  index.flexors: [[0.0, 0.0], [0.5, 0.9], [1.3, 0.9], [1.9, 0.0]]
  middle.flexors: [[0.1, 0.0], [0.6, 0.9], [1.3, 0.9], [1.9, 0.0]]
  ring.flexors: [[0.2, 0.0], [0.7, 0.9], [1.3, 0.9], [1.9, 0.0]]
  little.flexors: [[0.3, 0.0], [0.8, 0.9], [1.3, 0.9], [1.9, 0.0]]
  thumb.flexors: [[0.4, 0.0], [0.9, 0.7], [1.3, 0.7], [1.9, 0.0]]
hold: [forearm.pronation, wrist.flexion, wrist.abduction]
locked: [thumb.cmc_flexion, thumb.cmc_abduction, index.mcp_abduction, middle.mcp_abduction, ring.mcp_abduction, little.mcp_abduction]
camera:
  - {t: 0.0, preset: three-quarter}
  - {t: 2.0, preset: dorsal}
