# Named poses for pose-keyed scenes: joint -> degrees from the rest pose (positive flexes, or
# deviates the wrist radially); a joint left out stays at rest. Every pose here is reachable
# by the default hand's muscles from rest with the wrist free: `hand-render poses --check`
# reports the steady-state error the controller reaches (under 5 degrees at every joint), and
# a test holds the library to it. The poses from `asl0` on name the 25-degree hand's joints
# (thumb CMC, finger spread); the thesis hand (`--model thesis`) takes only those before them,
# and a scene on it that uses a later one gets an error naming the joint it lacks. The thesis
# hand has no intrinsic muscles (interossei, lumbricals), so each of its fingers' three
# joints is driven by two flexors and two extensor slips, and some combinations (an MCP
# flexed with its PIP straight, the ring finger's MCP far past its PIP) are out of its reach.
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
# The 25-degree hand's poses. Where the thumb's pad meets a finger's (asl0, asl6-asl9, ok,
# pinch, tripod), the angles are where the muscles settle a pose that overshoots into the
# contact with collisions on, the two pulps' soft tissue stopping each other: held as targets,
# the pads then meet, skin to skin, with collisions on or off (the README lists the gaps).
# asl1 and key_grip, whose thumbs lie on curled fingers, were settled the same way.
# ASL 0, the O: the thumb's pad meets the index's, the other fingers curve round beside it.
asl0: {thumb.cmc_flexion: 0, thumb.cmc_abduction: 9, thumb.mcp: 7, thumb.ip: -5,
  index.mcp: 44, index.pip: 40, index.dip: 25, middle.mcp: 50, middle.pip: 52,
  middle.dip: 35, ring.mcp_abduction: -7, ring.mcp: 33, ring.pip: 48, ring.dip: 32,
  little.mcp_abduction: -2, little.mcp: 54, little.pip: 41, little.dip: 42}
# ASL 1: the index up, the others curled under the thumb.
asl1: {thumb.cmc_flexion: -8, thumb.cmc_abduction: 0, thumb.mcp: 23, thumb.ip: 56,
  index.mcp: 0, index.pip: 0, index.dip: 0, middle.mcp: 42, middle.pip: 41, middle.dip: 32,
  ring.mcp: 38, ring.pip: 59, ring.dip: 50, little.mcp: 48, little.pip: 43, little.dip: 53}
# ASL 2: index and middle up and apart in a V, the thumb over the curled ring and little.
asl2: {thumb.cmc_flexion: 10, thumb.cmc_abduction: 10, thumb.mcp: 20, thumb.ip: 40,
  index.mcp_abduction: 10, index.mcp: 0, index.pip: 0, index.dip: 0, middle.mcp_abduction: -10,
  middle.mcp: 5, middle.pip: 0, middle.dip: 0, ring.mcp: 38, ring.pip: 62, ring.dip: 50,
  little.mcp: 43, little.pip: 47, little.dip: 52}
# ASL 3: thumb, index and middle out (the thumb radially, in the palm's plane).
asl3: {thumb.cmc_flexion: -12, thumb.cmc_abduction: 0, thumb.mcp: -5, thumb.ip: -6,
  index.mcp_abduction: 10, index.mcp: 0, index.pip: 0, index.dip: 0, middle.mcp_abduction: -10,
  middle.mcp: 5, middle.pip: 0, middle.dip: 0, ring.mcp: 38, ring.pip: 62, ring.dip: 50,
  little.mcp: 43, little.pip: 47, little.dip: 52}
# ASL 4: four fingers up and spread, the thumb folded into the palm.
asl4: {thumb.cmc_flexion: 12, thumb.cmc_abduction: 10, thumb.mcp: 40, thumb.ip: 35,
  index.mcp_abduction: 10, index.mcp: -2, index.pip: -5, index.dip: -3, middle.mcp: -2,
  middle.pip: -5, middle.dip: -3, ring.mcp_abduction: 10, ring.mcp: -2, ring.pip: -5,
  ring.dip: -3, little.mcp_abduction: 15, little.mcp: -2, little.pip: -5, little.dip: -3}
# ASL 5: every finger out and spread, the thumb out radially.
asl5: {thumb.cmc_flexion: -12, thumb.cmc_abduction: 0, thumb.mcp: -5, thumb.ip: -6,
  index.mcp_abduction: 12, index.mcp: -2, index.pip: -5, index.dip: -3, middle.mcp: -2,
  middle.pip: -5, middle.dip: -3, ring.mcp_abduction: 12, ring.mcp: -2, ring.pip: -5,
  ring.dip: -3, little.mcp_abduction: 18, little.mcp: -2, little.pip: -5, little.dip: -3}
# ASL 6: the thumb opposed towards the little finger's pad, the others up and spread.
asl6: {thumb.cmc_flexion: 8, thumb.cmc_abduction: 13, thumb.mcp: 38, thumb.ip: -9,
  index.mcp_abduction: 9, index.mcp: 1, index.pip: -7, index.dip: -3, middle.mcp: -2,
  middle.pip: -5, middle.dip: -3, ring.mcp_abduction: 5, ring.mcp: -2, ring.pip: -5,
  ring.dip: -3, little.mcp_abduction: -12, little.mcp: 35, little.pip: 36, little.dip: 37}
# ASL 7: the thumb opposed towards the ring finger's pad.
asl7: {thumb.cmc_flexion: 7, thumb.cmc_abduction: 14, thumb.mcp: 34, thumb.ip: 2,
  index.mcp_abduction: 9, index.mcp: 1, index.pip: -7, index.dip: -3, middle.mcp: -2,
  middle.pip: -5, middle.dip: -3, ring.mcp_abduction: -4, ring.mcp: 38, ring.pip: 51,
  ring.dip: 30, little.mcp_abduction: 15, little.mcp: -2, little.pip: -7, little.dip: -3}
# ASL 8: the thumb opposed towards the middle finger's pad.
asl8: {thumb.cmc_flexion: 7, thumb.cmc_abduction: 13, thumb.mcp: 12, thumb.ip: 2,
  index.mcp_abduction: 9, index.mcp: 1, index.pip: -7, index.dip: -3, middle.mcp: 42,
  middle.pip: 38, middle.dip: 24, ring.mcp_abduction: 10, ring.mcp: -2, ring.pip: -5,
  ring.dip: -3, little.mcp_abduction: 15, little.mcp: -2, little.pip: -7, little.dip: -3}
# ASL 9: the thumb's pad meets the index's, the others up and spread.
asl9: {thumb.cmc_flexion: 0, thumb.cmc_abduction: 9, thumb.mcp: 8, thumb.ip: -5,
  index.mcp: 43, index.pip: 39, index.dip: 24, middle.mcp: -2, middle.pip: -5,
  middle.dip: -3, ring.mcp_abduction: 10, ring.mcp: -2, ring.pip: -5, ring.dip: -3,
  little.mcp_abduction: 15, little.mcp: -2, little.pip: -5, little.dip: -3}
# OK: thumb and index pads in a ring, the other three up and spread (asl9's thumb and index).
ok: {thumb.cmc_flexion: 0, thumb.cmc_abduction: 9, thumb.mcp: 8, thumb.ip: -5,
  index.mcp: 43, index.pip: 39, index.dip: 24, middle.mcp: -2, middle.pip: -5,
  middle.dip: -3, ring.mcp_abduction: 10, ring.mcp: -2, ring.pip: -5, ring.dip: -3,
  little.mcp_abduction: 15, little.mcp: -2, little.pip: -5, little.dip: -3}
# Peace: the V of asl2.
peace: {thumb.cmc_flexion: 10, thumb.cmc_abduction: 10, thumb.mcp: 20, thumb.ip: 40,
  index.mcp_abduction: 10, index.mcp: 0, index.pip: 0, index.dip: 0, middle.mcp_abduction: -10,
  middle.mcp: 5, middle.pip: 0, middle.dip: 0, ring.mcp: 38, ring.pip: 62, ring.dip: 50,
  little.mcp: 43, little.pip: 47, little.dip: 52}
# Pinch: thumb and index pads meeting, the others at rest.
pinch: {thumb.cmc_flexion: 0, thumb.cmc_abduction: 9, thumb.mcp: 8, thumb.ip: -5,
  index.mcp: 43, index.pip: 39, index.dip: 24}
# Key grip: the thumb's pad pressed to the radial side of the curled index.
key_grip: {thumb.cmc_flexion: -7, thumb.cmc_abduction: -1, thumb.mcp: 6, thumb.ip: 12,
  index.mcp: 63, index.pip: 70, index.dip: 72, middle.mcp: 51, middle.pip: 58, middle.dip: 45,
  ring.mcp: 38, ring.pip: 59, ring.dip: 48, little.mcp: 48, little.pip: 43, little.dip: 53}
# Tripod: thumb, index and middle pads brought together.
tripod: {thumb.cmc_flexion: 9, thumb.cmc_abduction: 13, thumb.mcp: 6, thumb.ip: -1,
  index.mcp_abduction: -5, index.mcp: 42, index.pip: 36, index.dip: 19,
  middle.mcp_abduction: 11, middle.mcp: 39, middle.pip: 33, middle.dip: 34}
# Splay: every finger extended and spread to near the end of its range, the thumb out.
splay: {thumb.cmc_flexion: -12, thumb.cmc_abduction: 0, thumb.mcp: -5, thumb.ip: -6,
  index.mcp_abduction: 18, index.mcp: -8, index.pip: -10, index.dip: -5, middle.mcp: -8,
  middle.pip: -6, middle.dip: -5, ring.mcp_abduction: 18, ring.mcp: -8, ring.pip: -6,
  ring.dip: -5, little.mcp_abduction: 27, little.mcp: -8, little.pip: -9, little.dip: -5}
# Claw: fingers hooked at every joint and spread, the thumb half flexed.
claw: {thumb.cmc_flexion: 0, thumb.cmc_abduction: 5, thumb.mcp: 15, thumb.ip: 20,
  index.mcp_abduction: 8, index.mcp: 28, index.pip: 30, index.dip: 45, middle.mcp: 28,
  middle.pip: 30, middle.dip: 45, ring.mcp_abduction: 8, ring.mcp: 28, ring.pip: 30,
  ring.dip: 45, little.mcp_abduction: 12, little.mcp: 26, little.pip: 28, little.dip: 45}
# Flat: fingers straight and together, the thumb alongside.
flat: {thumb.cmc_flexion: -5, thumb.cmc_abduction: 0, thumb.mcp: -5, thumb.ip: 0,
  index.mcp_abduction: -5, index.mcp: -2, index.pip: -5, index.dip: -3, middle.mcp: -2,
  middle.pip: -5, middle.dip: -3, ring.mcp_abduction: -5, ring.mcp: -2, ring.pip: -5,
  ring.dip: -3, little.mcp_abduction: -8, little.mcp: -2, little.pip: -5, little.dip: -3}
