# One threat message (paper II-D): a moving obstacle's state at `stamp`, in the world frame
# of the header of the ThreatArray that carries it.
int32 id                      # track id: equal ids are the same threat
time stamp                    # when the state was observed (not when it was sent)
geometry_msgs/Point position  # [m], world frame
geometry_msgs/Vector3 velocity  # [m/s], world frame
float64 radius                # [m], r_obstacle
