# No heave preview: the observation is the paper's four measurements (eq. 24).
steps: 0
stride: 1
kind: perfect
