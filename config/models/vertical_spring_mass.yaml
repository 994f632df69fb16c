# A 3 kg mass hanging from a 1200 N/m coil spring whose own mass is 0.6 kg (q = displacement
# from the static equilibrium, m). Gravity only stretches the spring to equilibrium and adds no
# stiffness; the spring's mass adds m_s/3 = 0.2 kg (Rayleigh): m_eq = 3.2 kg.
name: vertical spring-mass including the spring's mass
coordinate: linear
elements:
  - {type: mass, value: 3.0}
  - {type: spring, value: 1200.0, mass: 0.6}
  - {type: damper, value: 2.0}
