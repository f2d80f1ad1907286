# One WiFi scan: every access point heard; header.stamp is when the scan was taken,
# header.frame_id the frame of the antenna (usually base_link).
std_msgs/Header header
WifiAccessPoint[] access_points
