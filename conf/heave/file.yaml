# A recorded winch heave history as it comes off a ship (e.g. motion-reference-unit logs), docs/recorded_heave.md:
#   heave=file heave.path=/data/mru.csv
#   heave=file heave.path=log.csv heave.time_column=time heave.column=heave_mm heave.scale=0.001
source: file
path: ???            # CSV (one value per line, a header on line 1 naming columns, or the paper's one-row
                     # layout) or Parquet (.parquet, .pq)
dt: 0.1              # record step [s]: the rows' step, or the grid a timed log is resampled onto (linearly)
rate: gradient       # heave rate after resampling: gradient (numpy.gradient, default) | spectral (derivative
                     # of the band-limited interpolant: more accurate inside the record, rings near its ends)
name: recorded       # the history's name in the results (sea_state column)
column: null         # the heave column's name (null: the file's single column besides time_column)
time_column: null    # the times' column, numbers [s] or ISO 8601 timestamps (null: rows are dt apart)
scale: 1.0           # file units to metres (0.001 for mm, -1 to flip the sign); finite, not 0
gaps: error          # missing values or a time step > 1.5 dt: error (name the first line) | interpolate
                     # (linear, up to max_gap_s; reports the samples filled)
max_gap_s: 0.5       # longest gap [s] that gaps=interpolate fills (the time without a valid sample)
