# A loop world for the study (docs/study.md): a ring of tubes (j1 - j2 - j3 -
# j4 - j1, ~390 m round) that a planner can circle, two dead-end side tubes
# off the ring and the entrance tube from the skylight; ~600 m of tubes,
# radii 3.5-6 m, rough walls and boulders. Larger than a 15-minute mission
# covers at 0.8 m/s; the loop tells apart planners that re-visit and those
# that close it.
name: loop
seed: 23
roughness: 0.3
boulders: 50
nodes:
  - {id: skylight, pos: [0, 0, 0]}
  - {id: j1, pos: [55, 0, -3]}
  - {id: j2, pos: [140, 35, -6]}
  - {id: j3, pos: [125, 120, -8]}
  - {id: j4, pos: [35, 105, -5]}
  - {id: end_east, pos: [215, 150, -10]}
  - {id: end_west, pos: [-25, 160, -4]}
tubes:
  - {from: skylight, to: j1, radius: [5.0, 6.0]}
  - {from: j1, to: j2, radius: [6.0, 5.0]}
  - {from: j2, to: j3, radius: [5.0, 5.5]}
  - {from: j3, to: j4, radius: [5.5, 4.5]}
  - {from: j4, to: j1, radius: [4.5, 6.0]}
  - {from: j3, to: end_east, radius: [4.5, 3.5]}
  - {from: j4, to: end_west, radius: [4.0, 3.5]}
skylight: skylight
start: {pos: [3, 0, 0], yaw: 0}
