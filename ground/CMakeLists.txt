mcq_components(plan report app)
