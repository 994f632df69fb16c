# Four oscillators side by side, one per damping regime (m = 1 kg, k = 100 N/m, so the
# critical damping is 20 N*s/m), for oscillator_group:
#   .venv/bin/oscillator_group --namespaces undamped underdamped critical overdamped \
#       --ros-args --params-file config/four_regimes.yaml
/**:
  ros__parameters:
    mass: 1.0
    stiffness: 100.0
    rate: 100.0
    initial_position: 0.1
/undamped/sdof_oscillator:
  ros__parameters:
    damping: 0.0
/underdamped/sdof_oscillator:
  ros__parameters:
    damping: 2.0
/critical/sdof_oscillator:
  ros__parameters:
    damping: 20.0
/overdamped/sdof_oscillator:
  ros__parameters:
    damping: 60.0
