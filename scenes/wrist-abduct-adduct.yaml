# Figure 5.8 (abduction and adduction): the wrist deviates radially with its abductor group,
# relaxes, then ulnarly with its adductor group, seen from the back of the hand. Both groups
# mix flexors and extensors, so flexion is locked to show the deviation alone.
# On the thesis's 16-degree hand, as in the figure.
model: thesis
duration: 3.0
camera: dorsal
framing: arm
activations:
  wrist.abductors: [[0.0, 0.0], [0.5, 0.6], [1.0, 0.6], [1.3, 0.0]]
  wrist.adductors: [[0.0, 0.0], [1.5, 0.0], [2.0, 0.6], [2.5, 0.6], [2.8, 0.0]]
locked: [wrist.flexion]
