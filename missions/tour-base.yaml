# The base of missions/campaign-tours.yaml: the shipped guidance and simulation settings that
# every random tour is flown with. The tour sets the start, the start heading, the waypoints
# and max_time (docs/campaigns.md, "Tours"); the start and the waypoint here are placeholders,
# so that this file is also a mission of its own (`bauv mission missions/tour-base.yaml`).
name: tour-base
initial_state:
  position: [0.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, 0.0]
waypoints:
  - [10.0, 0.0, 0.0]
guidance: {}                       # the shipped guidance (docs/model.md, "Guidance")
simulation: {max_time: 300.0, coast_time: 0.0}   # no coast: a tour is judged by its legs
