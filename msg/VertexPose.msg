# Where the merger placed one camera vertex (merger ~vertex_poses, docs/merger.md).
Header header                         # frame_id: the grid map's frame
string appearance_map                 # the camera robot's map
uint64 vertex_id
string grid_map
geometry_msgs/PoseWithCovariance pose # covariance x/y = sigma^2; z, roll, pitch, yaw 1e6 (not estimated)
float64 confidence                    # overlap confidence, 0..1
