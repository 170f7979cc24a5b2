# The true future heave z_winch(t_k + j stride dt), j = 1..steps, appended to the observation:
# 25 samples 0.2 s apart, 5 s ahead (an explicit oracle input, the paper's "known from predictions").
steps: 25
stride: 2
kind: perfect
