mcq_components(dynamics world sensors engine app)
