# Fingers spread and closed: from rest the hand splays every finger as far as it goes (the
# named pose `splay`), closes them flat and together (`flat`), splays again and relaxes. The
# interossei do the spreading, seen from the back of the hand. On the 25-degree hand.
duration: 3.0
camera: dorsal
poses:
  - { t: 0.0, pose: rest }
  - { t: 0.8, pose: splay }
  - { t: 1.0, pose: splay }
  - { t: 1.6, pose: flat }
  - { t: 2.0, pose: flat }
  - { t: 2.6, pose: splay }
  - { t: 3.0, pose: rest }
