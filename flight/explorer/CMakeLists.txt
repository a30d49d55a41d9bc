# flight/explorer: component not written yet
