mcq_components(map_core mission control mapping explorer planner gbplanner autonomy onboard app)
