# A horizontal lever pivoted at O (q = rotation in rad): a 2 kg mass 0.3 m on one side, a 1 kg
# mass 0.5 m on the other, held by a 2000 N/m spring 0.2 m from O and a 5 N*s/m dashpot at the
# 1 kg mass. Gravity only sets the static deflection of a horizontal lever, so it adds no
# stiffness. m_eq = 0.02 + 2*0.3^2 + 1*0.5^2 = 0.45 kg*m^2, k_eq = 2000*0.2^2 = 80 N*m/rad,
# c_eq = 5*0.5^2 = 1.25 N*m*s/rad.
name: lever with masses on both sides
coordinate: angular
elements:
  - {type: inertia, value: 0.02}               # the lever bar about O
  - {type: mass, value: 2.0, ratio: 0.3}       # moves 0.3 m per rad
  - {type: mass, value: 1.0, ratio: -0.5}      # other side: moves the other way
  - {type: spring, value: 2000.0, ratio: 0.2}
  - {type: damper, value: 5.0, ratio: -0.5}
