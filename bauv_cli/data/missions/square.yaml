# A 10 m square from the origin, heading north (psi = 0: along +x).
name: square
initial_state:
  position: [0.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, 0.0]
waypoints:
  - [10.0, 0.0, 0.0]
  - [10.0, 10.0, 0.0]
  - [0.0, 10.0, 0.0]
  - [0.0, 0.0, 0.0]
guidance: {}
simulation: {max_time: 400.0, coast_time: 5.0}
