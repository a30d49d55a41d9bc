# flight/mission: component not written yet
