# Counting one to five on the fingers, a count each half second, from the controller's
# named poses count1 ... count5 (assets/hand/poses.yaml).
duration: 3.6
camera: palmar
poses:
  - { t: 0.0, pose: rest }
  - { t: 0.6, pose: count1 }
  - { t: 1.1, pose: count2 }
  - { t: 1.6, pose: count3 }
  - { t: 2.1, pose: count4 }
  - { t: 2.6, pose: count5 }
  - { t: 3.6, pose: count5 }
