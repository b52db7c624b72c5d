# Every cluster recognised in one cloud (header: the cloud's stamp, the map frame).
Header header
vantage_ros/Detection[] detections
