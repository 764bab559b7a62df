"""What the goal_dispatch checkers share: sending a pose to goal_dispatch and waiting for its report."""
import math
import threading
import time

import rospy
from actionlib_msgs.msg import GoalID
from geometry_msgs.msg import PoseStamped
from objsearch_msgs.msg import GoalReport

OUTCOMES = {
    v: k for k, v in vars(GoalReport).items() if k.isupper() and isinstance(v, int) and not k.startswith("_")
}


class Dispatch:
    """A client of the goal_dispatch node's topics."""

    def __init__(self):
        self.lock = threading.Lock()
        self.reports = []
        self.accepted = []
        subscribers = [
            rospy.Subscriber("goal_dispatch/report", GoalReport, self._on_report),
            rospy.Subscriber("goal_dispatch/accepted", GoalID, self._on_accepted),
        ]
        self.goals = rospy.Publisher("goal_dispatch/goal", PoseStamped, queue_size=10)
        self.cancels = rospy.Publisher("goal_dispatch/cancel", GoalID, queue_size=10)
        deadline = time.time() + 30
        topics = [self.goals, self.cancels] + subscribers
        while any(t.get_num_connections() == 0 for t in topics):
            if time.time() > deadline:
                raise AssertionError("goal_dispatch is not connected on its four topics within 30 s")
            time.sleep(0.1)

    def _on_report(self, m):
        with self.lock:
            self.reports.append(m)

    def _on_accepted(self, m):
        with self.lock:
            self.accepted.append(m.id)

    def send(self, x, y=0.0, yaw=0.0):
        """Sends a goal in the map frame; returns its id (the next one goal_dispatch accepts), or None when none
        is accepted within 5 s."""
        with self.lock:
            before = len(self.accepted)
        self.publish(x, y, yaw)
        deadline = time.time() + 5
        while time.time() < deadline:
            with self.lock:
                if len(self.accepted) > before:
                    return self.accepted[before]
            time.sleep(0.05)
        return None

    def publish(self, x, y=0.0, yaw=0.0, frame="map"):
        """Publishes a goal on goal_dispatch/goal."""
        msg = PoseStamped()
        msg.header.frame_id = frame
        msg.header.stamp = rospy.Time.now()
        msg.pose.position.x = x
        msg.pose.position.y = y
        msg.pose.orientation.z = math.sin(yaw / 2)
        msg.pose.orientation.w = math.cos(yaw / 2)
        self.goals.publish(msg)

    def cancel(self, goal_id=""):
        self.cancels.publish(GoalID(id=goal_id))

    def report(self, goal_id, timeout):
        """The report of goal `goal_id` (None after `timeout` s)."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            with self.lock:
                for r in self.reports:
                    if r.id == goal_id:
                        return r
            time.sleep(0.05)
        return None

    def expect(self, test, goal_id, outcome, timeout, reason=None):
        """Asserts (on the unittest.TestCase `test`) that goal `goal_id` ends with `outcome` within `timeout` s."""
        test.assertIsNotNone(goal_id, "goal_dispatch accepted no goal")
        r = self.report(goal_id, timeout)
        test.assertIsNotNone(r, "no report of goal %s within %s s" % (goal_id, timeout))
        test.assertEqual(OUTCOMES[r.outcome], OUTCOMES[outcome], r.reason)
        if reason is not None:
            test.assertIn(reason, r.reason)
        test.assertGreaterEqual(r.elapsed, 0.0)
        return r
