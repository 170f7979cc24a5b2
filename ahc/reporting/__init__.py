"""Reports of many runs: one tidy table, the paper's Table 3 beside ours, figures, a markdown page."""
