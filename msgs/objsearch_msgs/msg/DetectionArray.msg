# Everything one detector found in one sensor reading, plus what it looked for and did not find.

# Sensor frame (frame_id) and the time of the reading (stamp).
std_msgs/Header header
# Pose of the sensor in the `map` frame at the time of the reading; meaningful when has_sensor_pose_map is true.
# Planners use it to turn a missed detection into an "absent" observation at the cells the sensor covered.
geometry_msgs/Pose sensor_pose_map
# True when sensor_pose_map was computed.
bool has_sensor_pose_map
# Object classes (or instance names) the detector searched for in this reading. A searched object with no
# entry in `detections` was not seen: the semantic map records evidence seen(Obj, Place, ...) = false.
string[] searched
# The objects found.
Detection[] detections
