# A palm-out wave: the open hand turns the palm to the camera by the forearm's rotation and
# swings between radial and ulnar deviation at the wrist, the forearm rocking with it, twice a
# second; the fingers stay at rest. On the 25-degree hand (the thesis hand has no
# forearm rotation).
duration: 3.0
camera: palmar
named_poses:
  wave_radial: { forearm.pronation: -15, wrist.abduction: 15, wrist.flexion: -10 }
  wave_ulnar: { forearm.pronation: -35, wrist.abduction: -25, wrist.flexion: -10 }
poses:
  - { t: 0.0, pose: rest }
  - { t: 0.5, pose: wave_radial }
  - { t: 1.0, pose: wave_ulnar }
  - { t: 1.5, pose: wave_radial }
  - { t: 2.0, pose: wave_ulnar }
  - { t: 2.5, pose: wave_radial }
  - { t: 3.0, pose: rest }
