#!/usr/bin/python3
"""rostest checker: the ROS tools work on every node of a running team search (launch/team_search.launch).

`rosnode info` on every node (it must answer with its publications, subscriptions and address; its
Connections section fails on rosrust 0.9's nodes, whose slave API does not implement getBusInfo: "ERROR: remote
call failed: Method not implemented", printed here as a warning, not hidden), `rostopic hz` on the
outputs that stream, `rostopic list` (every output) and `rostopic echo` on two latched ones, `rosbag record -a` for a few seconds (the bag must
hold every output), and a team_relay started with its topics remapped must publish on the remapped names.

Private parameters: none.
"""
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
import yaml

ROBOTS = ("robot1", "robot2")
NODES = ["/map_server", "/team_relay"] + ["/%s/%s" % (r, n) for r in ROBOTS
                                         for n in ("base_sim", "grid_camera_sim", "vs_planner")]
STREAMING = ["/tf"] + ["/%s/%s" % (r, t) for r in ROBOTS
                       for t in ("base_pose_ground_truth", "team_belief", "teammate_beliefs", "detections")]
LATCHED = ["/map"] + ["/%s/%s" % (r, t) for r in ROBOTS
                      for t in ("belief_map/coke", "belief_map/cereal", "plan", "current_goal")]


def run(cmd, timeout):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                          timeout=timeout)


class CheckTeamTools(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        deadline = time.time() + 20
        while time.time() < deadline:
            listed = run(["rosnode", "list"], 10).stdout.split()
            if all(n in listed for n in NODES):
                break
            time.sleep(0.5)
        # Let every robot take a few readings and plan.
        rospy.wait_for_message("/robot1/current_goal", rospy.AnyMsg, timeout=20)
        rospy.wait_for_message("/robot2/current_goal", rospy.AnyMsg, timeout=20)

    def test_rosnode_info_answers_for_every_node(self):
        listed = run(["rosnode", "list"], 10).stdout.split()
        self.assertTrue(all(n in listed for n in NODES), listed)
        # One rosnode info per node (given several, it stops at the first node's getBusInfo error), in parallel.
        procs = [subprocess.Popen(["rosnode", "info", n], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  universal_newlines=True) for n in NODES]
        for node, p in zip(NODES, procs):
            info = p.communicate(timeout=60)[0]
            self.assertIn("Node [%s]" % node, info, info)
            self.assertIn("Publications:", info, info)
            self.assertIn("Subscriptions:", info, info)
            self.assertRegex(info, r"contacting node http://", info)
            errors = [line for line in info.splitlines() if "ERROR" in line]
            if errors:
                sys.stderr.write("WARNING rosnode info %s: %s\n" % (node, errors))

    def test_rostopic_hz_on_the_streaming_outputs_and_echo_on_the_latched(self):
        # One rostopic hz for every streaming output (its table: topic, rate, ...), read until each topic
        # has a rate (python start-up under load takes seconds).
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        hz = subprocess.Popen(["rostopic", "hz", "-w", "10"] + STREAMING, stdout=subprocess.PIPE, env=env,
                              stderr=subprocess.STDOUT, universal_newlines=True)
        rates, lines = {}, []

        def read():
            for line in hz.stdout:
                lines.append(line)
                cols = line.split()
                if len(cols) >= 2 and cols[0] in STREAMING:
                    try:
                        rates[cols[0]] = float(cols[1])
                    except ValueError:
                        pass
        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        deadline = time.time() + 25
        while time.time() < deadline and len(rates) < len(STREAMING):
            time.sleep(0.5)
        hz.send_signal(signal.SIGINT)
        hz.wait(timeout=10)
        self.assertEqual(sorted(rates), sorted(STREAMING), "rates %s; output %s" % (rates, lines[-20:]))
        self.assertTrue(all(r > 0 for r in rates.values()), rates)
        sys.stderr.write("team_tools: rostopic hz: %s\n" % rates)
        listed = run(["rostopic", "list"], 15).stdout.split()
        self.assertTrue(all(t in listed for t in STREAMING + LATCHED), listed)
        for t in ("/robot1/belief_map/coke", "/robot2/plan"):
            out = run(["rostopic", "echo", "-n", "1", "--noarr", t], 15)
            self.assertEqual(out.returncode, 0, "%s: %s" % (t, out.stdout[-500:]))
            self.assertIn("frame_id: \"map\"", out.stdout, t)

    def test_rosbag_record_all_holds_every_output(self):
        bag = os.path.join(tempfile.mkdtemp(prefix="objsearch-team-bag-"), "team.bag")
        rec = subprocess.Popen(["rosbag", "record", "-a", "-O", bag, "--duration=5"], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, universal_newlines=True)
        out = rec.communicate(timeout=30)[0]
        self.assertTrue(os.path.exists(bag), out)
        info = yaml.safe_load(run(["rosbag", "info", "--yaml", bag], 30).stdout)
        topics = {t["topic"]: t["messages"] for t in info.get("topics", [])}
        for t in STREAMING + LATCHED:
            self.assertGreater(topics.get(t, 0), 0, "%s not in the bag: %s" % (t, sorted(topics)))

    def test_a_remapped_team_relay_publishes_on_the_remapped_names(self):
        relay = subprocess.Popen(["rosrun", "objsearch", "team_relay", "__name:=remapped_relay",
                                  "_robots:=robot1 robot2", "_csr:=1.0",
                                  "/robot1/teammate_beliefs:=/remapped/robot1_beliefs",
                                  "/robot2/teammate_beliefs:=/remapped/robot2_beliefs"],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
        try:
            from objsearch_msgs.msg import TeamBelief
            got = rospy.wait_for_message("/remapped/robot2_beliefs", TeamBelief, timeout=20)
            self.assertEqual(got.robot_id, "robot1")
            info = run(["rosnode", "info", "/remapped_relay"], 20).stdout
            self.assertIn("/remapped/robot1_beliefs", info, info)
            self.assertIn("/remapped/robot2_beliefs", info, info)
            pubs = info.split("Subscriptions:")[0]
            self.assertNotIn("/robot1/teammate_beliefs", pubs, info)
        finally:
            relay.terminate()
            relay.communicate(timeout=10)


if __name__ == "__main__":
    rospy.init_node("check_team_tools")
    rostest.rosrun("objsearch", "check_team_tools", CheckTeamTools)
