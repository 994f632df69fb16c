# Parameters of `make run` (bringup) and the launch files. The node keys /**/name match the
# nodes in any namespace (ros2 launch sdof_ros sdof.launch.py namespace:=robot).
# A lightly damped 1.59 Hz oscillator: omega_n = sqrt(k/m) = 10 rad/s, zeta = c/(2 sqrt(k m)) = 0.05.
/**/sdof_oscillator:
  ros__parameters:
    mass: 1.0               # kg (kg*m^2 for an angular coordinate)
    stiffness: 100.0        # N/m
    damping: 1.0            # N*s/m
    initial_position: 0.1   # m
    initial_velocity: 0.0   # m/s
    rate: 100.0             # Hz
    joint_name: sdof

/**/sdof_diagnostics:
  ros__parameters:
    target_node: sdof_oscillator
    critical_damping_tolerance: 1.0e-9
