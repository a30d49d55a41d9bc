mcq_components(dynamics world sensors faults engine app)
