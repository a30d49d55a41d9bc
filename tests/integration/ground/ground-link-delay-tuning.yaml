# The flight's tuning for a link with a 10 s round trip (ground-link-delay.yaml):
# the link watch's limit above the round trip. In lockstep it is also how far
# the mission may run ahead of the ground's newest echo: 20 s of mission time
# per round trip, where the default 5 s would hold the mission to half of wall
# time (docs/ground-link.md).
ground_link:
  lost_after_s: 20
