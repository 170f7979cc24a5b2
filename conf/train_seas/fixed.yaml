# One training sea: train.sea_state at the ship's heading (ship.heading_deg), as the paper trains.
kind: fixed
