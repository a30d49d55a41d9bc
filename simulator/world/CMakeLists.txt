# simulator/world: component not written yet
