# The studio look: a fist keyed as a pose under a translucent skin, the key light's shadows
# caught on a floor behind the hand, on a warm grey backdrop (the README's second frame).
duration: 1.25
fps: 24
resolution: [960, 540]
camera: three-quarter
skin: translucent
shadows: on
floor: shadow
background: "#d8d4cc"
poses:
  - {t: 0.0, pose: rest}
  - {t: 0.75, pose: fist}
