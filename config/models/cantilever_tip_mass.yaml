# A steel cantilever, 0.3 m long, 20 mm wide and 5 mm thick, with a 0.5 kg mass at its tip
# (q = tip deflection, m). I = b h^3/12 = 2.0833e-10 m^4, k = 3EI/L^3 = 4629.6 N/m; the beam's
# own 0.2355 kg (7850 kg/m^3) adds its Rayleigh tip mass 33/140 * 0.2355 = 0.0555 kg.
name: cantilever with a tip mass and the beam's own mass
coordinate: linear
damping_ratio: 0.005
elements:
  - {type: mass, value: 0.5}
  - {type: cantilever, E: 200.0e+9, I: 2.0833333333333333e-10, L: 0.3, mass: 0.2355}
