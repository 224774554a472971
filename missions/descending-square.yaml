# A descending square on the trimmed vehicle (issue 19, item 3): every leg turns 90 deg and
# goes 0.8 m deeper (a square spiral), so depth must change while the vehicle turns.
name: descending-square
vehicle: ../configs/bauv-trimmed.yaml
initial_state:
  position: [0.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, 0.0]
waypoints:
  - [15.0, 0.0, 0.8]
  - [15.0, 15.0, 1.6]
  - [0.0, 15.0, 2.4]
  - [0.0, 0.0, 3.2]
guidance: {radius: 0.5, turn_radius: 0.76, lead_time: 1.0, approach_distance: 6.9,
           cruise_frequency: 2.0, turn_frequency: 3.5, lookahead: 4.6}
depth: {max_depth: 5.0}
simulation: {max_time: 600.0}
