# flight/planner: component not written yet
