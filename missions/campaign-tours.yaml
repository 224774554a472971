# The tour field test (issue 18): 100 random planar tours of 3-6 waypoints in a 30 m box,
# legs of 2-15 m, 35 % of the turns sharper than 150 deg, a random start heading, each flown
# with every guidance law of the axis: 100 tours x 3 laws = 300 missions.
# Run it with `bauv campaign missions/campaign-tours.yaml`; what it is and what it found:
# docs/campaigns.md, "Tours", and docs/results.md.
name: campaign-tours
base:
  mission: tour-base.yaml          # the shipped guidance; each tour sets start, waypoints, max_time
design: tours
runs: 300                          # a check: 3 laws x 100 tours
tours:
  count: 100
  seed: 18                         # tour k follows from (seed, k) alone
  box: 30.0                        # [m]: every start and waypoint in [-15, 15]^2
  waypoints: [3, 6]                # per tour, uniform
  leg_length: [2.0, 15.0]          # [m], uniform
  sharp_turn_fraction: 0.35        # the share of turns sharper than sharp_turn_deg
  sharp_turn_deg: 150.0
  time_per_metre: 4.0              # max_time = time_margin + time_per_metre x the tour's length
  time_margin: 60.0                # [s]
axes:
  - path: mission.guidance.law
    values: [los, paper, proportional]   # los: the default (docs/model.md, "The los law")
