# issue 23's campaign benchmarks (bench/results.md): bauv campaign bench/campaigns/headings-1000.yaml --workers 2
name: headings-1000
base:
  mission: paper-table4
design: grid
runs: 1000
axes:
  - path: mission.initial_state.attitude_deg.2
    range: {start: -180.0, stop: 179.9, step: 0.36}
