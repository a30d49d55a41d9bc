name: two-branch              # free text
seed: 7                       # all randomness (roughness, boulders) derives from it
roughness: 0.3                # m, amplitude of wall noise (0 = smooth)
boulders: 40                  # boulders scattered on tube floors
nodes:                        # where tubes meet or end; metres, z up
  - {id: skylight, pos: [0, 0, 0]}
  - {id: j1, pos: [60, 0, -3]}
  - {id: end_a, pos: [110, 30, -5]}
  - {id: end_b, pos: [100, -40, -4]}
tubes:                        # radius at 'from' and at 'to', metres
  - {from: skylight, to: j1, radius: [5.0, 6.0]}
  - {from: j1, to: end_a, radius: [6.0, 3.0]}
  - {from: j1, to: end_b, radius: [4.0, 4.0]}
skylight: skylight            # node whose tube opens to the surface: the entrance
start: {pos: [3, 0, 0], yaw: 0}   # vehicle start, inside a tube (yaw in radians)
