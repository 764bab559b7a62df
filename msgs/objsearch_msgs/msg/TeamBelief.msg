# One robot's broadcast to its teammates in multirobot visual search (paper B, section 3.5):
# for every target a belief over the search grid's cells and a discovery flag, plus the robot's action map.
# Receivers merge it with their own (Eq. 13, 14). Packets may be lost: nothing depends on receiving every one.

# Time of the broadcast; frame_id is the frame of the grid, normally "map".
std_msgs/Header header
# Sender's robot id, e.g. "robot_0".
string robot_id
# Sender's broadcast counter, +1 per packet: receivers drop stale or repeated packets and can measure the
# communication success rate from the gaps.
uint32 sequence
# Geometry of the search grid: width and height in cells, cell side, pose of cell (0, 0)'s lower-left corner.
# Cells are row-major, row 0 at the bottom, as in nav_msgs/OccupancyGrid.
nav_msgs/MapMetaData grid
# The sender's pose in `map` when it sent the packet (for target choice traded off against distance).
geometry_msgs/Pose robot_pose
# Target names (the target list TL), e.g. ["coke", "cereal"].
string[] targets
# Beliefs, target-major: cell j of target i is beliefs[i * width * height + j]; each target's block sums to 1.
float32[] beliefs
# Discovery flag per target, same order as `targets` (f_i of Eq. 14).
bool[] discovered
# How often the sender visited or analysed each cell (m_j of Eq. 13, possibly decayed), width * height entries.
float32[] action_map
# Index into `targets` of the target the sender is searching for now, or -1 for none.
int32 current_target
