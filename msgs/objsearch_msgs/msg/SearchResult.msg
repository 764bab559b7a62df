# The end of one robot's grid search (vs_planner, paper B): each target's answer, the distance travelled and the
# time taken. Published latched on search_result when every target is found or the time limit ran out.

# When the search ended; frame_id is the frame of the positions, normally "map".
std_msgs/Header header
# The robot's id, e.g. "robot1".
string robot_id
# Why it ended: "found" (every target found) or "time" (~max_time ran out first).
string reason
# Target names, and for each, same order: found (its belief passed the threshold here or at a teammate), the
# answer cell (where it was found, else the most probable cell) as an index into the search grid `grid`
# (row-major, row 0 at the bottom) and as the cell's centre in the map frame, and the belief in that cell.
string[] targets
bool[] found
uint32[] cells
geometry_msgs/Point[] positions
float64[] confidence
# Geometry of the search grid (cells of `resolution` m).
nav_msgs/MapMetaData grid
# Distance the robot travelled (m) and the time since the search started (s).
float64 distance
float64 time
# Readings (scene analyses) applied.
uint32 analyses
