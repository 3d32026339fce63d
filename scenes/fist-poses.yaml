# A fist keyed as poses, not muscles: the controller finds the activations that close the
# hand from rest, hold it, open the index finger to point, and close it again, while the free
# wrist stays level (the finger flexors cross it; the wrist muscles are co-activated to hold it).
duration: 3.0
camera: radial
poses:
  - { t: 0.0, pose: rest }
  - { t: 0.8, pose: fist }
  - { t: 1.6, pose: fist, joints: { index.mcp: 0, index.pip: 0, index.dip: 0 } }
  - { t: 2.4, pose: fist }
