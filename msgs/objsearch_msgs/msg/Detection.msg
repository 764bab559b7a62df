# One object instance seen by one detector in one sensor reading.
# Published inside a DetectionArray, whose header gives the sensor frame and the time of the reading.

# Object class as the semantic map names it, e.g. "cereal_box", "sodacan".
string object_class
# Instance name in the semantic map, e.g. "coke"; empty when the detector only knows the class.
string instance_id
# Detector score in [0, 1]; 1 = certain.
float32 confidence
# Object pose in the sensor frame (DetectionArray.header.frame_id), metres.
geometry_msgs/Pose pose_sensor
# Object pose in the `map` frame; meaningful only when has_pose_map is true (tf may be unavailable).
geometry_msgs/Pose pose_map
# True when pose_map was computed.
bool has_pose_map
# Distance from the sensor origin to the object (m), as used by paper B's Eq. 16 (robot pose + range + bearing).
float32 range
# Horizontal angle from the sensor's forward axis to the object (rad), counter-clockwise positive (REP 103).
float32 bearing
# Image region of the object for 2D detectors; all zero when the detection has no image region.
sensor_msgs/RegionOfInterest roi
# Which detector produced it, e.g. "pcl_clusters", "orb_homography", "colour_blob", "sim".
string detector
