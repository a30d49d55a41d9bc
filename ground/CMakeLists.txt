mcq_components(plan report mcap foxglove app)
