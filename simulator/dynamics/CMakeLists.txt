# simulator/dynamics: component not written yet
