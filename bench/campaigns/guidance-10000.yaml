# issue 23's campaign benchmarks (bench/results.md): bauv campaign bench/campaigns/guidance-10000.yaml --workers 2
name: guidance-10000
base:
  mission: paper-table4
design: grid
runs: 10000
axes:
  - path: mission.guidance.deadband_deg
    values: [2.5, 5.0, 7.5, 10.0, 12.5, 15.0, 20.0, 25.0, 30.0, 45.0]
  - path: mission.guidance.update_period
    values: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5]
  - path: mission.initial_state.attitude_deg.2
    range: {start: -180.0, stop: 179.0, step: 3.6}
