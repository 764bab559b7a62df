# The beliefs of one node (semantic map or a room's planner) over the locations of several objects.

# Time of the belief (stamp); frame_id is the frame of the positions, normally "map".
std_msgs/Header header
# Who holds this belief, e.g. "semantic_map" or "pomdp_ir/kitchen".
string source
# Planner step counter (0 for the prior before the first action); the semantic map leaves it 0.
uint32 step
# One belief per object.
ObjectBelief[] beliefs
