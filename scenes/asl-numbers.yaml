# The American Sign Language numbers 0 to 9, a number each half second: the controller moves
# to each named pose (asl0 ... asl9 in assets/hand/poses.yaml) in 0.35 s and holds it 0.15 s,
# seen from the palmar side under the studio look. On the 25-degree hand (the default); in 0,
# 6, 7, 8 and 9 the thumb's pad meets a finger's, within 2 mm skin to skin.
duration: 5.2
fps: 24
camera: palmar
skin: translucent
shadows: on
floor: shadow
background: "#d8d4cc"
poses:
  - {t: 0.0, pose: rest}
  - {t: 0.45, pose: asl0}
  - {t: 0.50, pose: asl0}
  - {t: 0.85, pose: asl1}
  - {t: 1.00, pose: asl1}
  - {t: 1.35, pose: asl2}
  - {t: 1.50, pose: asl2}
  - {t: 1.85, pose: asl3}
  - {t: 2.00, pose: asl3}
  - {t: 2.35, pose: asl4}
  - {t: 2.50, pose: asl4}
  - {t: 2.85, pose: asl5}
  - {t: 3.00, pose: asl5}
  - {t: 3.35, pose: asl6}
  - {t: 3.50, pose: asl6}
  - {t: 3.85, pose: asl7}
  - {t: 4.00, pose: asl7}
  - {t: 4.35, pose: asl8}
  - {t: 4.50, pose: asl8}
  - {t: 4.85, pose: asl9}
  - {t: 5.00, pose: asl9}
  - {t: 5.20, pose: asl9}
