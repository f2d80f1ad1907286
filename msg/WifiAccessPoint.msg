# One access point heard in a WiFi scan.
string bssid        # six lower-case hex pairs joined by ':'
string ssid
uint32 frequency    # MHz
float32 rssi        # dBm, finite, in [-120, 0]
