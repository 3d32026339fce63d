# Figure 5.8 (flexion and extension): the wrist flexes with its flexor group, relaxes, then
# extends with its extensor group (the extensors are about twice as strong, so they are
# driven at 0.4 against the flexors' 1.0); the finger muscles stay off.
# On the thesis's 16-degree hand, as in the figure.
model: thesis
duration: 3.0
camera: radial
framing: arm
activations:
  wrist.flexors: [[0.0, 0.0], [0.5, 1.0], [1.0, 1.0], [1.3, 0.0]]
  wrist.extensors: [[0.0, 0.0], [1.5, 0.0], [2.0, 0.4], [2.5, 0.4], [2.8, 0.0]]
