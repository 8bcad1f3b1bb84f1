# simulator: added by the simulator issue
