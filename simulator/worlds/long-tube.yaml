# A long tube for the energy-aware return test (tests/integration/flight/
# test_energy_return.cpp): 260 m with one gentle bend, radius 4-5 m, far
# longer than a small battery can explore and fly back; no junction, so
# exploration runs straight ahead until the energy says go home.
name: long-tube
seed: 11
roughness: 0.2
boulders: 6
nodes:
  - {id: skylight, pos: [0, 0, 0]}
  - {id: bend, pos: [130, 0, -2]}
  - {id: end, pos: [255, 35, -4]}
tubes:
  - {from: skylight, to: bend, radius: [5.0, 4.5]}
  - {from: bend, to: end, radius: [4.5, 4.0]}
skylight: skylight
start: {pos: [4, 0, 0], yaw: 0}
