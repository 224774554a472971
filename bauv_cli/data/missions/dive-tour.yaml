# The 3-D acceptance tour of issue 19 on the trimmed vehicle (docs/model.md, "Depth control
# (issue 19, item 3)"): dive to 1.5 m, hold it over 8 m, turn while descending to 3 m, climb
# to 1 m. Every waypoint must be reached within the radius in 3-D.
name: dive-tour
vehicle: bauv-trimmed   # the built-in trimmed vehicle, configs/bauv-trimmed.yaml
initial_state:
  position: [0.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, 0.0]
waypoints:
  - [25.0, 0.0, 1.5]    # dive to 1.5 m
  - [33.0, 0.0, 1.5]    # hold 1.5 m over 8 m
  - [45.0, 20.0, 3.0]   # turn while descending to 3 m
  - [35.0, 35.0, 1.0]   # climb to 1 m
# the trimmed vehicle's turning-circle trial does not settle (it rises and pitches at the
# surface): the vehicle-dependent keys are the paper vehicle's trial values
guidance: {radius: 0.5, turn_radius: 0.76, lead_time: 1.0, approach_distance: 6.9,
           cruise_frequency: 2.0, turn_frequency: 3.5, lookahead: 4.6}
depth: {law: oblique}
simulation: {max_time: 600.0}
