# A descending staircase on the trimmed vehicle (issue 19, item 3): straight ahead, 1 m down,
# hold, 1 m down, hold, 1 m down: depth changes on straight legs only (the paper's case for the
# dorsoventral mode).
name: staircase
vehicle: ../configs/bauv-trimmed.yaml
initial_state:
  position: [0.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, 0.0]
waypoints:
  - [15.0, 0.0, 1.0]
  - [25.0, 0.0, 1.0]
  - [40.0, 0.0, 2.0]
  - [50.0, 0.0, 2.0]
  - [65.0, 0.0, 3.0]
guidance: {radius: 0.5, turn_radius: 0.76, lead_time: 1.0, approach_distance: 6.9,
           cruise_frequency: 2.0, turn_frequency: 3.5, lookahead: 4.6}
depth: {max_depth: 5.0}
simulation: {max_time: 600.0}
