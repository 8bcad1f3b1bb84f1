# The current set of threats (replaces the previous set; send an empty array to clear).
# header.frame_id: the world frame the positions and velocities are in; header.stamp: when
# the set was sent (the planner's sync_threats waits for a set stamped at the cycle time).
Header header
Threat[] threats
