mcq_components(mission control mapping explorer planner gbplanner autonomy onboard app)
