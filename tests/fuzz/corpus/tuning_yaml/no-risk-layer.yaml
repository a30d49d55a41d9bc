# D*+ without the risk term C_u/(d+1) (docs/planner.md, "Differences from the
# paper"): the 1.3 m clearance alone keeps the path off the walls. For
# comparing the two (ground/campaigns/risk-ablation.yaml); everything else is
# the default.
planner:
  risk_radius_vox: 0
