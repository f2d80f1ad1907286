"""Reading a Linux WiFi card for wifi_map_merge: parsing of `iw` and `nmcli` output and the
scan loop's decisions (busy card, cached results), free of ROS so pytest can test it."""
