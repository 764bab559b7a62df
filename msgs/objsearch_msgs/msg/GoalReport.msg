# How one goal sent to move_base through goal_dispatch ended (published on goal_dispatch/report).
uint8 ARRIVED=1          # move_base reached the goal
uint8 CANCELLED=2        # cancelled on request
uint8 REPLACED=3         # replaced by the next goal before it was over
uint8 NOT_ARRIVED=4      # move_base gave up or lost it (aborted, preempted by someone else, forgotten)
uint8 REJECTED=5         # move_base refused it, or the pose was not usable
uint8 SERVER_VANISHED=6  # no move_base within server_timeout, or it stopped while the goal was in progress
uint8 TIMED_OUT=7        # not over within goal_timeout (cancelled)

std_msgs/Header header   # when the goal ended
string id                # the actionlib goal id
uint8 outcome            # one of the constants above
string reason            # why, in words (move_base's text when it gave one)
geometry_msgs/PoseStamped goal  # where the goal was to go
float64 elapsed          # seconds from taking the goal to this report
