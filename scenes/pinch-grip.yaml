# A pinch grip: the thumb opposes and meets the index finger pad to pad (the named pose
# `pinch`), holds, lets go, then closes on the curled index's side in a key grip (`key_grip`)
# and opens, seen from the thumb's side. On the 25-degree hand.
duration: 3.5
camera: radial
poses:
  - { t: 0.0, pose: rest }
  - { t: 0.6, pose: pinch }
  - { t: 1.3, pose: pinch }
  - { t: 1.8, pose: rest }
  - { t: 2.4, pose: key_grip }
  - { t: 3.0, pose: key_grip }
  - { t: 3.5, pose: rest }
