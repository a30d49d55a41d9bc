# A short mission with mcq_sim and mcq_flight in podman containers
# (tests/integration/ground/test_containers.cpp, docs/containers.md).
name: containers
world: simulator/worlds/straight.yaml
plan: containers_plan.yaml
seed: 1
lockstep: true
sim_time_limit_s: 300
wall_time_limit_s: 600
