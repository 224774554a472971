# A lawnmower at 2 m depth on the trimmed vehicle (issue 19, item 3): dive to 2 m on the first
# leg, then three long legs and two turns at constant depth.
name: lawnmower-2m
vehicle: ../configs/bauv-trimmed.yaml
initial_state:
  position: [0.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, 0.0]
waypoints:
  - [25.0, 0.0, 2.0]
  - [25.0, 8.0, 2.0]
  - [5.0, 8.0, 2.0]
  - [5.0, 16.0, 2.0]
  - [25.0, 16.0, 2.0]
# the trimmed vehicle's turning-circle trial does not settle: the paper vehicle's trial values
guidance: {radius: 0.5, turn_radius: 0.76, lead_time: 1.0, approach_distance: 6.9,
           cruise_frequency: 2.0, turn_frequency: 3.5, lookahead: 4.6}
depth: {max_depth: 5.0}
simulation: {max_time: 800.0}
