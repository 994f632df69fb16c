# Two steel shafts joined by a gear pair, each clamped at its far end (q = rotation of gear 1,
# rad). Gear 2 turns 0.5 rad per rad of gear 1, so what sits on shaft 2 is reflected by 0.5^2:
# J_eq = J1 + 0.25 J2, k_eq = k1 + 0.25 k2 with k = G (pi d^4/32) / L.
name: geared pair of shafts
coordinate: angular
elements:
  - {type: inertia, value: 0.002}                           # gear 1 and its hub
  - {type: inertia, value: 0.05, ratio: 0.5}                # gear 2 with a flywheel
  - {type: shaft, G: 79.3e+9, d: 0.01, L: 0.4}              # shaft 1
  - {type: shaft, G: 79.3e+9, d: 0.02, L: 0.6, ratio: 0.5}  # shaft 2
  - {type: torsional_damper, value: 0.01}                   # bearing friction, linearised
