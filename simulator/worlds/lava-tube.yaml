# The default demo world: a multi-branch Martian lava tube, ~390 m of tubes,
# radii 3-8 m, four junctions (j1..j3 and the bends), six dead ends, wall
# roughness and boulders. The entrance is a skylight shaft above 'skylight';
# the vehicle starts just inside, under the shaft's rim. Yaw in radians.
name: lava-tube
seed: 42
roughness: 0.35
boulders: 60
nodes:
  - {id: skylight,  pos: [0, 0, 0]}
  - {id: j1,        pos: [45, 5, -4]}
  - {id: j2,        pos: [95, -10, -8]}
  - {id: j3,        pos: [140, 15, -10]}
  - {id: n1,        pos: [55, 30, -5]}
  - {id: end_north, pos: [70, 55, -6]}
  - {id: s1,        pos: [100, -35, -10]}
  - {id: end_south, pos: [110, -60, -12]}
  - {id: e1,        pos: [170, 25, -12]}
  - {id: end_east,  pos: [200, 10, -14]}
  - {id: end_ne,    pos: [160, 55, -9]}
  - {id: end_small, pos: [80, -30, -7]}
tubes:
  - {from: skylight, to: j1,        radius: [6.0, 7.0]}
  - {from: j1,       to: j2,        radius: [7.0, 8.0]}
  - {from: j2,       to: j3,        radius: [8.0, 6.0]}
  - {from: j1,       to: n1,        radius: [5.0, 4.5]}
  - {from: n1,       to: end_north, radius: [4.5, 3.5]}
  - {from: j2,       to: s1,        radius: [5.0, 4.0]}
  - {from: s1,       to: end_south, radius: [4.0, 3.0]}
  - {from: j3,       to: e1,        radius: [6.0, 5.5]}
  - {from: e1,       to: end_east,  radius: [5.5, 4.0]}
  - {from: j3,       to: end_ne,    radius: [4.0, 3.0]}
  - {from: j2,       to: end_small, radius: [3.5, 3.0]}
skylight: skylight
start: {pos: [6, 0, -1], yaw: 0}
