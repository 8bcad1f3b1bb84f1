# omnidwa_sim's ground truth, once per planning cycle (docs/ros.md).
Header header
float64 clearance             # [m] ground-truth minimum clearance since the last status (capped)
float64 min_clearance         # [m] over the whole flight
uint32 collisions             # ground-truth contacts so far
uint32 lockstep_timeouts      # cycles where no command for the cycle's odometry arrived in time
float64 distance              # [m] flown
string last_event
