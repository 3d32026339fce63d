# The clinical opposition test: the thumb goes to each fingertip in turn, index to little,
# and back, half a second each, the other fingers up and spread (the named poses pinch,
# asl8, asl7 and asl6), seen from the palm under the studio look. On the 25-degree hand. It
# meets the index's pad (1.5 mm between the pulps) but stops 11 mm short of the middle's and
# ring's and 17 mm of the little's: the thumb's CMC reaches about 15 degrees of palmar
# abduction under the muscles, where those pads need 28-49 (README, Contacts between digits).
duration: 4.5
camera: palmar
skin: translucent
shadows: on
floor: shadow
background: "#d8d4cc"
poses:
  - {t: 0.0, pose: rest}
  - {t: 0.5, pose: pinch}
  - {t: 0.7, pose: pinch}
  - {t: 1.2, pose: asl8}
  - {t: 1.4, pose: asl8}
  - {t: 1.9, pose: asl7}
  - {t: 2.1, pose: asl7}
  - {t: 2.6, pose: asl6}
  - {t: 2.8, pose: asl6}
  - {t: 3.3, pose: asl7}
  - {t: 3.5, pose: asl8}
  - {t: 3.7, pose: pinch}
  - {t: 4.1, pose: pinch}
  - {t: 4.5, pose: rest}
