# The belief over where one object is, among the candidate locations of one room, plus "not in this room".
# probabilities[i] belongs to locations[i]; sum(probabilities) + p_none = 1.

# Object instance name in the semantic map, e.g. "coke".
string object
# Its class, e.g. "sodacan".
string object_class
# Room the candidate locations belong to, e.g. "kitchen".
string room
# Candidate location names (immovable objects or places), e.g. ["table_1", "table_2"].
string[] locations
# Centre of each location in the `map` frame (m), same order as `locations`.
geometry_msgs/Point[] positions
# Probability that the object is at each location, same order as `locations`.
float64[] probabilities
# Probability that the object is at none of the locations (paper A's "none": not in this room).
float64 p_none
# The location the planner has committed to (POMDP-IR commit action): a name from `locations`, "none", or
# empty while no commitment has been made.
string committed
