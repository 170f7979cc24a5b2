# A causal Butterworth low-pass on the measured heave and rate, for comparison (it lags the waves).
kind: lowpass
cutoff: 1.5   # rad/s
order: 2
