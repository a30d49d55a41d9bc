# ground/plan: component not written yet
