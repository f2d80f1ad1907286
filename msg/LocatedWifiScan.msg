# A WiFi scan placed in a grid map's frame (the SLAM pose at the scan's own time).
time stamp
float64 x
float64 y
uint32 cluster      # index into WifiMap.cluster_centroids
WifiAccessPoint[] access_points
