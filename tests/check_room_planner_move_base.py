#!/usr/bin/python3
"""rostest checker: room_planner and a move_base that is not (or no longer) there (issue #20 item 4).

1. move_base sends status but nothing subscribes to move_base/goal for WINDOW s, and until the planner is done
   computing: no goal may vanish. Once a
   subscriber comes, a goal must reach it, and while there was none the planner must have said (terminal or
   /rosout) that it waits for move_base.
2. The real move_base (base_sim) dies (SIGKILL) right after the planner's first goal: the planner must say so,
   naming move_base, within NOTICE s (it used to wait 180 s in silence).

The checker starts the planner (and, for 2, map_server and base_sim) itself with rosrun, to read their terminal
output and to kill them; it acts as move_base's status publisher in 1."""
import os
import signal
import sys
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest
from actionlib_msgs.msg import GoalStatusArray
from move_base_msgs.msg import MoveBaseActionGoal

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
import watch  # noqa: E402

WINDOW = 10.0
NOTICE = 15.0
SHARE = rospkg.RosPack().get_path("objsearch")
MAP = os.path.join(SHARE, "maps", "kitchen.pl")


def planner(name):
    kb = os.path.join(tempfile.mkdtemp(prefix="planner-"), "kb.pl")
    return watch.Process(["rosrun", "objsearch", "room_planner", MAP, "__name:=" + name, "_kb:=" + kb])


def said_move_base(process, rosout, node, t0):
    """The first line naming move_base that the planner said after t0, on its terminal or on /rosout."""
    return process.out.find(r"move_base", t0) or rosout.lines.find(rosout.of(node) + r".*move_base", t0)


class PlannerAndMoveBase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rosout = watch.Rosout()

    def test_1_no_goal_vanishes_while_nothing_subscribes_to_move_base_goal(self):
        status = rospy.Publisher("move_base/status", GoalStatusArray, queue_size=1)
        beat = rospy.Timer(rospy.Duration(0.2), lambda _: status.publish(GoalStatusArray()))
        p = planner("planner_no_subscriber")
        goals = []
        sub = None
        try:
            t0 = time.time()
            # At least WINDOW s, and until the planner is done computing (its POMDP solved) and waits: a goal it
            # sent without a subscriber would be gone by then.
            time.sleep(WINDOW)
            watch.wait_idle(p.proc.pid)
            window = time.time() - t0
            self.assertTrue(p.alive(), "room_planner ended without a goal subscriber:\n" + p.out.timed(t0))
            waited = said_move_base(p, self.rosout, "/planner_no_subscriber", t0)
            sub = rospy.Subscriber("move_base/goal", MoveBaseActionGoal, lambda g: goals.append((time.time(), g)))
            arrived = watch.wait_until(lambda: goals, 30.0)
            self.assertTrue(arrived, "no goal reached move_base/goal within 30 s of its first subscriber (the "
                                     "planner ran %.0f s without one: a goal sent then vanished); the planner "
                                     "said (seconds since it started):\n%s" % (window, p.out.timed(t0)))
            print("room_planner_move_base: goal %r arrived %.1f s after the planner started (the subscriber came "
                  "at %.1f s)" % (goals[0][1].goal_id.id, goals[0][0] - t0, window))
            self.assertIsNotNone(waited, "in %.0f s without a subscriber on move_base/goal the planner said nothing "
                                         "naming move_base; it said (seconds since it started):\n%s"
                                 % (window, p.out.timed(t0)))
        finally:
            beat.shutdown()
            status.unregister()
            if sub is not None:
                sub.unregister()
            p.stop(signal.SIGTERM, timeout=5)

    def test_2_the_planner_says_promptly_when_move_base_dies_mid_goal(self):
        sim = [watch.Process(["rosrun", "objsearch", "map_server", os.path.join(SHARE, "maps", "kitchen.yaml")]),
               watch.Process(["rosrun", "objsearch", "base_sim", "_x:=1.05", "_y:=0.5", "_yaw:=1.5708"])]
        base_sim = sim[1]
        goals = []
        sub = rospy.Subscriber("move_base/goal", MoveBaseActionGoal, goals.append)
        p = None
        try:
            rospy.wait_for_message("move_base/status", GoalStatusArray, timeout=30)
            p = planner("planner_losing_move_base")
            self.assertTrue(watch.wait_until(lambda: goals, 60.0),
                            "the planner sent no goal to a running base_sim in 60 s:\n" + p.out.text())
            os.kill(base_sim.proc.pid, signal.SIGKILL)
            killed = time.time()
            told = None
            deadline = killed + NOTICE
            while told is None and time.time() < deadline:
                told = said_move_base(p, self.rosout, "/planner_losing_move_base", killed)
                time.sleep(0.1)
            self.assertIsNotNone(told, "move_base (base_sim) was killed during goal %r: in %.0f s the planner said "
                                       "nothing naming move_base (alive: %s); it said (seconds since the kill):\n%s"
                                 % (goals[0].goal_id.id, NOTICE, p.alive(), p.out.timed(killed)))
            print("room_planner_move_base: the planner said %.1f s after move_base died: %s"
                  % (told[0] - killed, told[1]))
        finally:
            sub.unregister()
            if p is not None:
                p.stop(signal.SIGTERM, timeout=5)
            for s in reversed(sim):
                s.stop()


if __name__ == "__main__":
    rospy.init_node("check_room_planner_move_base")
    rostest.rosrun("objsearch", "check_room_planner_move_base", PlannerAndMoveBase, sys.argv)
