# A multi-level descent for the study (docs/study.md): three levels of tubes
# about 15 m apart (z ~ -2, -16 and -31 m) joined by two steep ramps (~30 deg),
# each level with a junction and a dead end; ~560 m of tubes, radii 3.5-6 m.
# Larger than a 15-minute mission covers at 0.8 m/s; it tells apart planners
# that keep to one level from those that go down.
name: descent
seed: 31
roughness: 0.3
boulders: 50
nodes:
  - {id: skylight, pos: [0, 0, 0]}
  - {id: l0, pos: [50, 0, -2]}
  - {id: end_l0, pos: [90, -45, -3]}
  - {id: l1_top, pos: [75, 15, -15]}
  - {id: l1, pos: [150, 25, -17]}
  - {id: end_l1, pos: [125, -55, -18]}
  - {id: l2_top, pos: [175, 45, -30]}
  - {id: l2, pos: [260, 60, -32]}
  - {id: end_l2a, pos: [235, -25, -33]}
  - {id: end_l2b, pos: [320, 125, -34]}
tubes:
  - {from: skylight, to: l0, radius: [5.0, 6.0]}
  - {from: l0, to: end_l0, radius: [5.0, 3.5]}
  - {from: l0, to: l1_top, radius: [5.0, 5.0]}
  - {from: l1_top, to: l1, radius: [5.0, 6.0]}
  - {from: l1, to: end_l1, radius: [5.0, 3.5]}
  - {from: l1, to: l2_top, radius: [5.0, 5.0]}
  - {from: l2_top, to: l2, radius: [5.0, 6.0]}
  - {from: l2, to: end_l2a, radius: [5.0, 3.5]}
  - {from: l2, to: end_l2b, radius: [5.0, 4.0]}
skylight: skylight
start: {pos: [3, 0, 0], yaw: 0}
