mcq_components(mission control mapping explorer planner autonomy onboard app)
