# simulator/sensors: component not written yet
