# ground/report: component not written yet
