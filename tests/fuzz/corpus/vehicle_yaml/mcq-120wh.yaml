# The baseline vehicle with a 120 Wh pack (twice the baseline's 60 Wh): about
# 38 minutes of hover, enough for the paper's ~1700 s mission to 99 % of the
# tube with the 20 % reserve. The mass is kept at the baseline's 2.5 kg: the
# flight's controller model carries that mass (flight tuning), so a heavier
# vehicle needs its tuning changed too. Every other number is the baseline's.
battery:
  capacity_Wh: 120.0
