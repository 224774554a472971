# The paper's Table 4 mission (one waypoint, from (1, 0) to (-5, 15)) flown over a grid of the
# guidance's dead-band and update period, from three start headings: 10 x 9 x 3 = 270 missions.
# Run it with `bauv campaign missions/campaign-guidance.yaml` (docs/campaigns.md); what it found
# is in docs/campaigns.md, "What the shipped campaign found".
name: campaign-guidance
base:
  mission: paper-table4            # the built-in mission (missions/paper-table4.yaml)
design: grid
runs: 270                          # a check: the grid's count
axes:
  - path: mission.guidance.deadband_deg         # the heading-error band of straight flapping [deg]
    values: [2.5, 5.0, 7.5, 10.0, 12.5, 15.0, 20.0, 25.0, 30.0, 45.0]
  - path: mission.guidance.update_period        # time between two flapping decisions [s]
    range: {start: 0.25, stop: 2.25, step: 0.25}
  - path: mission.initial_state.attitude_deg.2  # start heading psi [deg]; the paper's is -90
    values: [-90.0, 0.0, 90.0]
