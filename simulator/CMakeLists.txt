mcq_components(dynamics world sensors app)
