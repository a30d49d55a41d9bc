# D*+ without the forward search from the vehicle (docs/planner.md): every
# repair is the plain D* Lite loop, as in the paper. For comparing the two
# (ground/campaigns/planner-ablation.yaml); everything else is the default.
planner:
  forward_budget: 0
