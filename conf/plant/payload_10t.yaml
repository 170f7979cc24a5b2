# A 10 t payload: mechanical poles -1.89 +- 16.7j rad/s, holding pressure 94 MPa (beyond a real
# pump's rating: the model has no pressure limit).
defaults:
  - nominal
  - _self_

name: payload_10t
m: 10000.0
