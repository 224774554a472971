# The paper's Set 3, second simulation (Table 5, Figure 20): four waypoints.
name: paper-table5
initial_state:
  position: [1.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, -90.0]
waypoints:
  - [-5.0, 15.0, 0.0]
  - [0.0, 30.0, 0.0]
  - [5.0, 15.0, 0.0]
  - [0.0, 0.0, 0.0]
guidance: {law: paper}             # the paper's if-then rules (Figure 10); the default is los
simulation: {max_time: 400.0, coast_time: 5.0}
