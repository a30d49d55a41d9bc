# flight/control: component not written yet
