# Named poses for pose-keyed scenes: joint -> degrees from the rest pose (positive flexes, or
# deviates the wrist radially); a joint left out stays at rest. Every pose here is reachable
# by the model's muscles from rest with the wrist free: `hand-render poses --check` reports
# the steady-state error the controller reaches (under 5 degrees at every joint), and a test
# holds the library to it. The model has no intrinsic hand muscles (interossei, lumbricals),
# so each finger's three joints are driven by two flexors and two extensor slips, and some
# combinations (an MCP flexed with its PIP straight, the ring finger's MCP far past its PIP)
# are out of reach.
rest: {}
fist:
  thumb.mcp: 15
  thumb.ip: 40
  index.mcp: 60
  index.pip: 60
  index.dip: 45
  middle.mcp: 55
  middle.pip: 58
  middle.dip: 45
  ring.mcp: 38
  ring.pip: 62
  ring.dip: 50
  little.mcp: 43
  little.pip: 47
  little.dip: 52
point:
  thumb.mcp: 15
  thumb.ip: 40
  middle.mcp: 55
  middle.pip: 58
  middle.dip: 45
  ring.mcp: 38
  ring.pip: 62
  ring.dip: 50
  little.mcp: 43
  little.pip: 47
  little.dip: 52
open:
  thumb.mcp: -20
  thumb.ip: -5
  index.mcp: -15
  index.pip: -10
  index.dip: -8
  middle.mcp: -12
  middle.pip: -12
  middle.dip: -8
  ring.mcp: -12
  ring.pip: -8
  ring.dip: -8
  little.mcp: -12
  little.pip: -8
  little.dip: -8
hook:
  index.mcp: 26
  index.pip: 35
  index.dip: 48
  middle.mcp: 27
  middle.pip: 27
  middle.dip: 48
  ring.mcp: 25
  # 40, not 45: the 25-degree hand's thesis ring flexors pull the finger towards the middle
  # one, and at 45 the fourth dorsal interosseous holds its spread only 5.3 degrees off.
  ring.pip: 40
  ring.dip: 45
  little.mcp: 21
  little.pip: 31
  little.dip: 50
thumbs_up:
  thumb.mcp: -20
  thumb.ip: -15
  index.mcp: 60
  index.pip: 60
  index.dip: 45
  middle.mcp: 55
  middle.pip: 58
  middle.dip: 45
  ring.mcp: 38
  ring.pip: 62
  ring.dip: 50
  little.mcp: 43
  little.pip: 47
  little.dip: 52
count1:
  thumb.mcp: 15
  thumb.ip: 40
  middle.mcp: 55
  middle.pip: 58
  middle.dip: 45
  ring.mcp: 38
  ring.pip: 62
  ring.dip: 50
  little.mcp: 43
  little.pip: 47
  little.dip: 52
count2:
  thumb.mcp: 15
  thumb.ip: 40
  ring.mcp: 38
  ring.pip: 62
  ring.dip: 50
  little.mcp: 43
  little.pip: 47
  little.dip: 52
count3:
  thumb.mcp: 15
  thumb.ip: 40
  little.mcp: 43
  little.pip: 47
  little.dip: 52
count4:
  thumb.mcp: 15
  thumb.ip: 40
count5:
  thumb.mcp: -20
  thumb.ip: -15
  index.mcp: -8
  index.pip: -4
  middle.mcp: -8
  middle.pip: -5
  ring.mcp: -8
  ring.pip: -4
  little.mcp: -8
  little.pip: -3
