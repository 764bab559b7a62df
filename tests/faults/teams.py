"""Good messages for paper B's team inputs that only a running planner can make (nodes.yaml `good_from`)."""
import time

import rospy
from objsearch_msgs.msg import DetectionArray, TeamBelief


def teammate_belief():
    """A well-formed teammate packet for vs_planner's `teammate_beliefs`: the planner's own next `team_belief`
    (its answer to one empty reading at the start pose, 28, 7), sent back as robot2's."""
    got = []
    sub = rospy.Subscriber("team_belief", TeamBelief, got.append)
    pub = rospy.Publisher("detections", DetectionArray, queue_size=1)
    deadline = time.time() + 30
    while (pub.get_num_connections() == 0 or sub.get_num_connections() == 0) and time.time() < deadline:
        time.sleep(0.05)
    reading = DetectionArray(searched=["coke"], has_sensor_pose_map=True)
    reading.header.frame_id, reading.header.stamp = "base_link", rospy.Time.now()
    reading.sensor_pose_map.position.x, reading.sensor_pose_map.position.y = 28.0, 7.0
    reading.sensor_pose_map.orientation.w = 1.0
    pub.publish(reading)
    while not got and time.time() < deadline:
        time.sleep(0.05)
    sub.unregister()
    pub.unregister()
    if not got:
        raise AssertionError("vs_planner published no team_belief within 30 s of a reading")
    belief = got[0]
    belief.robot_id, belief.sequence = "robot2", 1
    return belief
