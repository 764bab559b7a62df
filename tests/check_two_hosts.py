#!/usr/bin/python3
"""rostest checker: a two-robot team on two hosts with one ROS master, as a team is deployed on real robots.

The test makes two network namespaces joined by a veth pair with addresses only on that link
(10.200.N.1/30 and 10.200.N.2/30), runs a ROS master, map_server, robot1 and team_relay in the first
(`team_search.launch host:=1`, ROS_IP 10.200.N.1) and robot2 in the second (`host:=2`, ROS_IP 10.200.N.2,
ROS_MASTER_URI the first's), and removes both namespaces at the end, also when a check fails. It checks that
robot2's nodes are on the second host, that team beliefs crossed the link both ways through team_relay
(CSR 0.5), and that both robots report both targets found where they are (belief above 0.5).

Where network namespaces cannot be created (not root, no `ip`), the test says so on stderr and skips; under
`make test` (OBJSEARCH_REQUIRE_PREREQUISITES=1) or CI that is a failure.

Private parameters: truth ("name:x,y ..."), timeout (s, for the search).
"""
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
import yaml

STRICT_VAR = "OBJSEARCH_REQUIRE_PREREQUISITES"


def strict():
    """As core/test-prerequisites: a missing prerequisite fails under make test (the variable) or CI."""
    def on(var):
        v = os.environ.get(var, "")
        return v not in ("", "0", "false")
    return on("CI") or on(STRICT_VAR)


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, **kw)


class TwoHosts:
    """Two network namespaces joined by a veth pair, and the processes started in them."""

    def __init__(self):
        tag = "%d" % (os.getpid() % 100000)
        self.net = 200 + os.getpid() % 50
        self.ns = ["objsearch-a%s" % tag, "objsearch-b%s" % tag]
        self.veth = ["osa%s" % tag, "osb%s" % tag]
        self.ip = ["10.200.%d.1" % self.net, "10.200.%d.2" % self.net]
        self.procs = []
        self.created = []
        # Each host's ROS_HOME and the launch logs, kept after the test ($ROS_HOME/two_hosts, replaced each run).
        self.home = os.path.join(os.environ.get("ROS_HOME", tempfile.gettempdir()), "two_hosts")
        shutil.rmtree(self.home, ignore_errors=True)
        os.makedirs(self.home)

    def create(self):
        """Makes the namespaces and the link; returns None or what failed."""
        steps = [["ip", "netns", "add", self.ns[0]], ["ip", "netns", "add", self.ns[1]],
                 ["ip", "link", "add", self.veth[0], "type", "veth", "peer", "name", self.veth[1]],
                 ["ip", "link", "set", self.veth[0], "netns", self.ns[0]],
                 ["ip", "link", "set", self.veth[1], "netns", self.ns[1]]]
        for k in range(2):
            steps += [self.exec_in(k, ["ip", "addr", "add", self.ip[k] + "/30", "dev", self.veth[k]]),
                      self.exec_in(k, ["ip", "link", "set", self.veth[k], "up"]),
                      self.exec_in(k, ["ip", "link", "set", "lo", "up"])]
        if shutil.which("ip") is None:
            return "the ip command (iproute2)"
        for step in steps:
            r = run(step)
            if step[:3] == ["ip", "netns", "add"] and r.returncode == 0:
                self.created.append(step[3])
            if r.returncode != 0:
                return "%s: %s" % (" ".join(step), r.stdout.strip())
        r = run(self.exec_in(1, ["ping", "-c", "1", "-W", "2", self.ip[0]]))
        if r.returncode != 0 and shutil.which("ping"):
            return "ping over the link: %s" % r.stdout.strip()
        return None

    def exec_in(self, k, cmd):
        return ["ip", "netns", "exec", self.ns[k]] + cmd

    def env(self, k):
        env = dict(os.environ)
        env.pop("ROS_HOSTNAME", None)
        env["ROS_IP"] = self.ip[k]
        env["ROS_MASTER_URI"] = "http://%s:11311" % self.ip[0]
        env["ROS_HOME"] = os.path.join(self.home, "host%d" % (k + 1))
        return env

    def start(self, k, cmd, log):
        out = open(os.path.join(self.home, log), "w")
        p = subprocess.Popen(self.exec_in(k, cmd), env=self.env(k), stdout=out, stderr=subprocess.STDOUT,
                             start_new_session=True)
        self.procs.append(p)
        return p

    def call(self, k, cmd, timeout):
        return subprocess.run(self.exec_in(k, cmd), env=self.env(k), stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True, timeout=timeout)

    def remove(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        deadline = time.time() + 10
        for p in self.procs:
            try:
                p.wait(max(0.1, deadline - time.time()))
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        for ns in self.created:
            run(["ip", "netns", "del", ns])
        self.created = []


def echo_once(hosts, k, topic, timeout):
    """One message of `topic` as a dict, read on host k by rostopic; None when none came."""
    try:
        r = hosts.call(k, ["rostopic", "echo", "-n", "1", topic], timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    text = r.stdout.split("\n---")[0]
    try:
        msg = yaml.safe_load(text)
    except yaml.YAMLError:
        return None
    return msg if isinstance(msg, dict) else None


class CheckTwoHosts(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.truth = {}
        for item in rospy.get_param("~truth").split():
            name, xy = item.split(":")
            x, y = xy.split(",")
            cls.truth[name] = (float(x), float(y))
        cls.timeout = float(rospy.get_param("~timeout", 55.0))
        cls.hosts = TwoHosts()
        cls.missing = cls.hosts.create()
        if cls.missing:
            cls.hosts.remove()

    @classmethod
    def tearDownClass(cls):
        cls.hosts.remove()

    def test_a_team_on_two_hosts_shares_beliefs_and_finds_both_targets(self):
        if self.missing:
            msg = "two_hosts: cannot create network namespaces: %s" % self.missing
            if strict():
                self.fail("missing prerequisite: %s (run as root with iproute2; %s=1 or CI makes this a failure)"
                          % (msg, STRICT_VAR))
            sys.stderr.write("SKIP %s\n" % msg)
            self.skipTest(msg)
        h = self.hosts
        truth = " ".join("%s:%s,%s" % (n, x, y) for n, (x, y) in self.truth.items())
        h.start(0, ["roscore", "-p", "11311"], "roscore.log")
        up = False
        for _ in range(100):
            if h.call(0, ["rosnode", "list"], timeout=10).returncode == 0:
                up = True
                break
            time.sleep(0.2)
        self.assertTrue(up, "the master on host 1 did not come up")
        launch = ["roslaunch", "--wait", "objsearch", "team_search.launch", "csr:=0.5", "seed:=1",
                  "speed:=3.0", "look_period:=0.3", "camera_false_positive:=0.000001", "truth:=%s" % truth]
        h.start(0, launch + ["host:=1"], "host1.log")
        h.start(1, launch + ["host:=2"], "host2.log")
        start = time.time()
        results = {}
        for robot in ("robot1", "robot2"):
            left = max(1.0, self.timeout - (time.time() - start))
            results[robot] = echo_once(h, 0, "/%s/search_result" % robot, left)
        elapsed = time.time() - start
        # robot2's nodes run on host 2, robot1's on host 1.
        for robot, k in (("robot1", 0), ("robot2", 1)):
            info = h.call(0, ["rosnode", "info", "/%s/vs_planner" % robot], timeout=20).stdout
            self.assertIn("http://%s:" % h.ip[k], info, info)
        # Packets crossed the link both ways through team_relay.
        for robot in ("robot1", "robot2"):
            got = echo_once(h, 1 if robot == "robot2" else 0, "/%s/teammate_beliefs" % robot, 15)
            self.assertIsNotNone(got, "%s received no teammate packet" % robot)
            self.assertNotEqual(got["robot_id"], robot)
        logs = {n: open(os.path.join(h.home, n)).read()[-3000:] for n in ("host1.log", "host2.log")}
        for robot, res in results.items():
            self.assertIsNotNone(res, "%s: no search_result within %.0f s; logs: %s" % (robot, self.timeout, logs))
            self.assertEqual(res["reason"], "found", res)
            self.assertTrue(all(res["found"]), res)
        for name, (x, y) in self.truth.items():
            near = []
            for robot, res in results.items():
                i = list(res["targets"]).index(name)
                p = res["positions"][i]
                near.append((robot, round(math.hypot(p["x"] - x, p["y"] - y), 2), res["confidence"][i]))
            # Found means the belief passed 0.8 in that cell; teammates' packets merged since (Eq. 13) may have
            # spread it: above 0.5 it is still the answer.
            self.assertTrue(any(d < 1.5 and c > 0.5 for _, d, c in near), "%s: %s" % (name, near))
        sys.stderr.write("two_hosts: both targets found in %.1f s (wall, after the launch): %s\n" % (elapsed, {
            r: (res["found"], res["confidence"], res["time"], res["analyses"]) for r, res in results.items()}))


if __name__ == "__main__":
    rospy.init_node("check_two_hosts")
    rostest.rosrun("objsearch", "check_two_hosts", CheckTwoHosts)
