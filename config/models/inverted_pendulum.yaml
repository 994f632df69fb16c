# An inverted pendulum: 2 kg at 0.5 m above the pivot, held upright by two 200 N/m springs
# attached 0.3 m above the pivot on either side (q = tilt, rad). Gravity destabilises:
# k_eq = 2*200*0.3^2 - 2*g*0.5 = 36 - 9.807 = 26.19 N*m/rad, stable. With springs below
# m g arm / (2*0.3^2) = 54.5 N/m each it falls over (negative_stiffness, unstable_divergence).
name: inverted pendulum held by springs
coordinate: angular
elements:
  - {type: mass, value: 2.0, ratio: 0.5}
  - {type: gravity, mass: 2.0, arm: 0.5, inverted: true}
  - {type: spring, value: 200.0, ratio: 0.3}
  - {type: spring, value: 200.0, ratio: 0.3}
  - {type: damper, value: 1.0, ratio: 0.5}
