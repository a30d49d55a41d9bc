# flight/autonomy: not written yet
