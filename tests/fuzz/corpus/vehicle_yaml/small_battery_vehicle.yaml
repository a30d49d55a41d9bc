# The Mars baseline with a 15 Wh pack instead of 60 Wh: the energy-aware
# return then triggers after about a minute and a half of exploring, so the
# end-to-end test is a few minutes of wall time (tests/integration/flight/
# test_energy_return.cpp).
battery:
  capacity_Wh: 15.0
