# Where the merger placed a camera robot's vertices: one merge result as the robot got it back
# over LCM (appearance_mapper ~placements, docs/appearance.md). The arrays have one entry per
# vertex, in the same order.
Header header               # stamp: when the result was complete; frame_id empty (see frames)
string appearance_map       # the robot's map (its LCM robot id)
string merger               # the merger that sent the result, "robot/session"
int64 result_id
uint64[] vertex_ids
string[] grid_maps          # the grid map the vertex lies in; "" none (then position 0, 0)
string[] frames             # tf frame of grid_maps[i] (~grid_map_frames); "" when none
geometry_msgs/Point[] positions  # metres, in frames[i]
float64[] confidences       # overlap confidence, 0..1
float64[] sigmas            # position standard deviation, metres
