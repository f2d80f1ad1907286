# The WiFi map of one grid robot: every scan against its SLAM position, and the
# position clusters of the modified binary split (Erinc et al., Sec. III).
# header.frame_id is the grid map's frame.
std_msgs/Header header
string map_name
LocatedWifiScan[] scans
geometry_msgs/Point[] cluster_centroids
