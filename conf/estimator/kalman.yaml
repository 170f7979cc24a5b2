# A Kalman filter on a wave model fitted to the measured heave's spectrum (docs/estimation.md).
kind: kalman
# The wave model: `modes` damped oscillators (damping ratio `damping`) log-spaced on [omega_min, omega_max]
# [rad/s], their sum through a Butterworth low-pass of `rolloff_order` at omega_max.
modes: 8
omega_min: 0.25
omega_max: 1.5
damping: 0.1
rolloff_order: 6
# The noise model: density [m^2 s/rad] flat on noise_band [lo, hi] rad/s (a Butterworth high-pass of
# `noise_order` at lo, a first-order low-pass at hi); null: the noise group's (the sensor's data sheet).
noise_density: null
noise_band: null
noise_order: 6
# The fits of the wave model's intensities to the measured spectrum: at first_fit_s, twice as late each time
# until fit_window_s, then every refit_s [s]; each on the latest fit_window_s, Welch segments of segment_s.
first_fit_s: 20.0
fit_window_s: 600.0
refit_s: 1800.0
segment_s: 100.0
prior_rms: 0.1        # m: the model before the first fit, spread evenly over the modes
