# The paper's Table 4 mission (one waypoint, from (1, 0) to (-5, 15)) flown in ocean currents
# (docs/model.md, "Currents"): 5 speeds x 8 directions = 40 missions.
# Run it with `bauv campaign missions/campaign-currents.yaml`; what it found is in
# docs/campaigns.md, "Missions in a current".
name: campaign-currents
base:
  mission: paper-table4            # the built-in mission (missions/paper-table4.yaml)
design: grid
runs: 40                           # a check: the grid's count
axes:
  - path: mission.environment.current.speed          # [m/s]; the vehicle cruises at ~0.75
    values: [0.0, 0.1, 0.2, 0.3, 0.4]
  - path: mission.environment.current.direction_deg  # toward, from north clockwise [deg]
    values: [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0]
