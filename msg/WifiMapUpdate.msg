# Scans appended to a grid robot's WiFi map since its last WifiMap (m-explore's map_updates,
# for WiFi): the receiver appends `scans` to the map it holds when that map has exactly
# `first_scan` scans, and otherwise waits for the next whole WifiMap. A publisher sends the whole
# map instead when a scan moved (a SLAM correction) and at least every wifi_map_full_period s.
# header.frame_id is the grid map's frame.
std_msgs/Header header
string map_name
uint32 first_scan                    # scans of the map before these
LocatedWifiScan[] scans
geometry_msgs/Point[] cluster_centroids   # all of the map's clusters, as in WifiMap
