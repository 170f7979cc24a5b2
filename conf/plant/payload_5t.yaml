# A 5 t payload on the nominal winch (Table 2 has 1 t): the mechanical poles move from -12.5 +- 41.4j
# to -3.57 +- 22.8j rad/s and the holding pressure rises from 9.4 to 47 MPa (the model stays linear).
defaults:
  - nominal
  - _self_

name: payload_5t
m: 5000.0
