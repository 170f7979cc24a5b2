# No estimator: the controller acts on the raw measurement (the paper).
kind: none
