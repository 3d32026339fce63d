# Pointing: the index finger stays straight while the others curl and the thumb folds over
# them, then the hand relaxes; every activation comes from the pose controller.
duration: 2.5
camera: three-quarter
poses:
  - { t: 0.0, pose: rest }
  - { t: 0.8, pose: point }
  - { t: 1.8, pose: point }
  - { t: 2.5, pose: rest }
