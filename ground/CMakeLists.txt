mcq_components(plan report mcap app)
