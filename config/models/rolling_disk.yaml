# A uniform 4 kg disk of radius 0.1 m rolling without slip, its centre tied to a wall by a
# 1000 N/m spring (q = displacement of the centre, m). The disk turns 1/R = 10 rad per m, so
# its centroidal inertia J = m R^2/2 = 0.02 kg*m^2 adds J/R^2 = 2 kg: m_eq = 1.5 m = 6 kg.
name: disk rolling without slip on a spring
coordinate: linear
damping_ratio: 0.02
elements:
  - {type: mass, value: 4.0}                   # translation of the centre
  - {type: inertia, value: 0.02, ratio: 10.0}  # rotation: 10 rad per m
  - {type: spring, value: 1000.0}
