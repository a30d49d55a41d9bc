# flight/mapping: component not written yet
