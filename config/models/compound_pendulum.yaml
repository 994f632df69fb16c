# A uniform 1.5 kg rod, 0.6 m long, swinging about one end, with a 3 N*m/rad torsion spring at
# the pivot (q = angle from the vertical, rad). J_O = mL^2/12 + m(L/2)^2 = 0.18 kg*m^2
# (parallel axis), k_eq = 3 + m g L/2 = 7.413 N*m/rad (gravity, linearised for small angles).
name: compound pendulum with a torsion spring
coordinate: angular
elements:
  - {type: inertia, value: 0.045, parallel_axis: {mass: 1.5, offset: 0.3}}
  - {type: gravity, mass: 1.5, arm: 0.3}
  - {type: torsional_spring, value: 3.0}
  - {type: torsional_damper, value: 0.02}
