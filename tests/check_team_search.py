#!/usr/bin/python3
"""rostest checker: a team of vs_planners (launch/team_search.launch) finds both targets on the office floor.

Every robot's search result must say both targets found, and for each target the robot that discovered it
must name a cell within 1.5 m of where it is, with a belief above 0.5 (it passed 0.8 when discovered). team_relay must have delivered packets
to every robot (CSR 0.5: some, not all), and no robot may go back and forth between two goals (the same two
goal cells alternating four times in a row).

Private parameters: robots (names), truth ("name:x,y ..."), timeout (s).
"""
import math
import sys
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from objsearch_msgs.msg import SearchResult, TeamBelief


def alternations(goals):
    """The longest run of goals that alternate between two cells (a, b, a, b, ...)."""
    best = run = min(len(goals), 1)
    for i in range(2, len(goals)):
        if goals[i] == goals[i - 2] and goals[i] != goals[i - 1]:
            run = max(run, 2) + 1
        else:
            run = 2 if goals[i] != goals[i - 1] else 1
        best = max(best, run)
    return best


class CheckTeamSearch(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.robots = rospy.get_param("~robots").split()
        cls.truth = {}
        for item in rospy.get_param("~truth").split():
            name, xy = item.split(":")
            x, y = xy.split(",")
            cls.truth[name] = (float(x), float(y))
        timeout = float(rospy.get_param("~timeout", 120.0))
        cls.lock = threading.Lock()
        cls.received = {r: 0 for r in cls.robots}
        cls.sent = {r: 0 for r in cls.robots}
        cls.goals = {r: [] for r in cls.robots}
        cls.results = {}
        cls.subs = []
        for r in cls.robots:
            cls.subs.append(rospy.Subscriber("/%s/teammate_beliefs" % r, TeamBelief, cls.count(cls.received, r)))
            cls.subs.append(rospy.Subscriber("/%s/team_belief" % r, TeamBelief, cls.count(cls.sent, r)))
            cls.subs.append(rospy.Subscriber("/%s/current_goal" % r, PoseStamped, cls.on_goal(r)))
        start = rospy.get_time()
        for r in cls.robots:
            left = max(1.0, timeout - (rospy.get_time() - start))
            try:
                cls.results[r] = rospy.wait_for_message("/%s/search_result" % r, SearchResult, timeout=left)
            except rospy.ROSException:
                cls.results[r] = None
        cls.elapsed = rospy.get_time() - start
        sys.stderr.write("team_search: results after %.1f s: %s\n" % (cls.elapsed, {
            r: None if res is None else (res.found, [round(c, 3) for c in res.confidence], round(res.time, 1),
                                         round(res.distance, 1), res.analyses)
            for r, res in cls.results.items()}))

    @classmethod
    def count(cls, counts, robot):
        def on_packet(_msg):
            with cls.lock:
                counts[robot] += 1
        return on_packet

    @classmethod
    def on_goal(cls, robot):
        def on(msg):
            cell = (math.floor(msg.pose.position.x), math.floor(msg.pose.position.y))
            with cls.lock:
                cls.goals[robot].append(cell)
        return on

    def test_every_robot_reports_both_targets_found(self):
        for r in self.robots:
            res = self.results[r]
            self.assertIsNotNone(res, "%s published no search_result within the time limit (goals %s)"
                                 % (r, self.goals[r]))
            self.assertEqual(res.reason, "found", res)
            self.assertEqual(sorted(res.targets), sorted(self.truth), res)
            self.assertTrue(all(res.found), "%s: %s" % (r, res))

    def test_each_target_is_located_where_it_is(self):
        for name, (x, y) in self.truth.items():
            located = []
            for r in self.robots:
                res = self.results[r]
                if res is None:
                    continue
                i = list(res.targets).index(name)
                p = res.positions[i]
                located.append((r, round(math.hypot(p.x - x, p.y - y), 2), round(res.confidence[i], 3)))
            # Found means the belief passed 0.8 in that cell; teammates' packets merged since (Eq. 13) may have
            # spread it: above 0.5 it is still the answer.
            self.assertTrue(any(d < 1.5 and c > 0.5 for _, d, c in located),
                            "%s at (%s, %s): no robot located it within 1.5 m with belief > 0.5: %s"
                            % (name, x, y, located))

    def test_the_relay_delivered_some_but_not_all_packets(self):
        with self.lock:
            sent, received = dict(self.sent), dict(self.received)
        total_sent = sum(sent.values())
        total_received = sum(received.values())
        self.assertTrue(all(received[r] > 0 for r in self.robots), "received %s, sent %s" % (received, sent))
        # Two robots: each packet goes to one teammate, kept with probability 0.5.
        self.assertLess(total_received, total_sent, "received %s, sent %s" % (received, sent))

    def test_no_robot_goes_back_and_forth_between_two_goals(self):
        with self.lock:
            goals = {r: list(g) for r, g in self.goals.items()}
        for r, g in goals.items():
            self.assertLess(alternations(g), 5, "%s alternates between two goals: %s" % (r, g))


if __name__ == "__main__":
    rospy.init_node("check_team_search")
    rostest.rosrun("objsearch", "check_team_search", CheckTeamSearch)
