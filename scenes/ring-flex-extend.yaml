# Figure 5.5: the ring flexes with its flexors alone (to 1.0 s), relaxes, then extends with its
# extensors alone (1.5 s to 2.5 s), the wrist locked, as the thesis drives it: the point is
# which muscles move the ring, so the scene keys activations, not poses. On the thesis's
# 16-degree hand, as in the figure.
model: thesis
duration: 3.0
camera: radial
activations:
  ring.flexors: [[0.0, 0.0], [0.5, 1.0], [1.0, 1.0], [1.3, 0.0]]
  ring.extensors: [[0.0, 0.0], [1.5, 0.0], [2.0, 1.0], [2.5, 1.0], [2.8, 0.0]]
locked: [wrist.flexion, wrist.abduction]
