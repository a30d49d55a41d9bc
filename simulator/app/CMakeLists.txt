# simulator/app: component not written yet
