# A lawnmower survey (issue 18): 6 lines of 20 m, 3 m apart, joined by 3 m legs; the vehicle
# starts 3 m before the first line, heading along it. Judge it by how well it holds its lines:
# the legs' cross_track_rms (the survey lines are legs 2, 4, 6, 8, 10 and 12 of the leg table).
name: lawnmower
initial_state:
  position: [-3.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, 0.0]
waypoints:
  - [0.0, 0.0, 0.0]
  - [20.0, 0.0, 0.0]
  - [20.0, 3.0, 0.0]
  - [0.0, 3.0, 0.0]
  - [0.0, 6.0, 0.0]
  - [20.0, 6.0, 0.0]
  - [20.0, 9.0, 0.0]
  - [0.0, 9.0, 0.0]
  - [0.0, 12.0, 0.0]
  - [20.0, 12.0, 0.0]
  - [20.0, 15.0, 0.0]
  - [0.0, 15.0, 0.0]
guidance: {}                       # the shipped guidance: law los (docs/model.md, "The los law")
simulation: {max_time: 600.0, coast_time: 0.0}
