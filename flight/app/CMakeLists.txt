# flight/app: component not written yet
