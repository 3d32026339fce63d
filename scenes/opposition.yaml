# The clinical opposition test: the thumb goes to each fingertip in turn, index to little,
# and back, half a second each, the other fingers up and spread (the named poses pinch,
# asl8, asl7 and asl6), seen from the palm under the studio look. On the 25-degree hand.
# With collisions on, the fingertips' pulps stop each other: each pad meets the thumb's
# within 2 mm, skin to skin (README, Contacts between digits).
collisions: true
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
