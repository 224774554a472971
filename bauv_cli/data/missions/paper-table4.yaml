# The paper's Set 3, first simulation (Table 4, Figures 18-19): one waypoint.
name: paper-table4
initial_state:
  position: [1.0, 0.0, 0.0]        # x, y, z [m], earth frame (NED), z down
  attitude_deg: [0.0, 0.0, -90.0]  # phi, theta, psi [deg]
waypoints:
  - [-5.0, 15.0, 0.0]
guidance: {law: paper}             # the paper's if-then rules (Figure 10); the default is los
simulation: {max_time: 200.0, coast_time: 5.0}
