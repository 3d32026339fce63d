# A wave: the open hand swings between radial and ulnar deviation at the wrist, slightly
# extended, twice a second; the fingers hold the open pose.
duration: 3.0
camera: dorsal
named_poses:
  wave_radial: { wrist.abduction: 15, wrist.flexion: -10 }
  wave_ulnar: { wrist.abduction: -25, wrist.flexion: -10 }
poses:
  - { t: 0.0, pose: rest }
  - { t: 0.5, pose: wave_radial }
  - { t: 1.0, pose: wave_ulnar }
  - { t: 1.5, pose: wave_radial }
  - { t: 2.0, pose: wave_ulnar }
  - { t: 2.5, pose: wave_radial }
  - { t: 3.0, pose: rest }
