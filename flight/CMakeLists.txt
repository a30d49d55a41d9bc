mcq_components(mission control mapping explorer planner gbplanner autonomy app)
