# Every training history draws its own sea and heading (docs/training.md, "Training seas"):
# an entry of `seas` (a sea_state name, or a range {hs: [lo, hi] m, tp: [lo, hi] s, spectrum, gamma}
# drawn uniformly), chosen with `weights` (null: equally); the wave heading uniform in heading_deg [deg]
# (180 head seas, 90 beam seas); slew_deg: null (the ship group's crane) or [lo, hi] [deg]; sampling: random
# (each entry drawn independently) | stratified (every prefix of the pool holds each entry in proportion to its
# weight within one, so the first imitation.records histories cover every sea).
kind: random
seas: [slight, moderate, rough, very_rough, {hs: [2.0, 8.0], tp: [7.0, 13.0]}]
weights: null
heading_deg: [90.0, 180.0]
slew_deg: null
sampling: random
