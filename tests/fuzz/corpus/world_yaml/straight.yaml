# One straight smooth tube, for tests: radius 3 m, 40 m long along +x.
name: straight
seed: 1
roughness: 0.0
boulders: 0
nodes:
  - {id: skylight, pos: [0, 0, 0]}
  - {id: end, pos: [40, 0, 0]}
tubes:
  - {from: skylight, to: end, radius: [3.0, 3.0]}
skylight: skylight
start: {pos: [3, 0, 0], yaw: 0}
