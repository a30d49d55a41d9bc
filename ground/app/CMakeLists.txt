# ground/app: component not written yet
