# What one planning cycle of omnidwa_planner decided, and why (docs/ros.md).
Header header                 # stamp: the odometry stamp the cycle planned from
string state                  # supervisor state: follow_path, evade, goal_reached, stalled; or the node's own: fault, no_odometry, paused, no_path
string mode                   # DWA mode: standard, agile
string plan_status            # the DWA's status (ok, no_feasible_trajectory, goal_reached, invalid_input; "" when it did not run)
string reason                 # why the node commands a brake or hover ("" while flying normally)
string[] faults               # every boundary fault active this cycle, one text each
string message                # the planner's or supervisor's own message
bool braking                  # the command is the node's brake (zero twist), not the planner's
geometry_msgs/Twist command   # the commanded body twist
# Per-term costs of the chosen rollout (goal, path, head, look, clear, face): raw C and w * C
string[] cost_terms
float64[] costs
float64[] weighted_costs
float64 total_cost            # J of the chosen rollout
# Sample counts
uint32 sampled
uint32 evaluated
uint32 feasible
uint32 pruned
uint32 rejected_static        # eq. 1 against O_obs
uint32 rejected_unknown       # eq. 1 against O_u
uint32 rejected_tilt
uint32 rejected_unobserved
float64 planning_time         # [s] wall time of the cycle (diagnostic, not deterministic)
float64 progress              # [m] along the path
float64 path_length           # [m]
uint32 threats                # threat messages given to the supervisor
uint32 threats_at_risk
uint32 unknown_points         # |O_u|
string[] transitions          # supervisor transitions of this cycle
