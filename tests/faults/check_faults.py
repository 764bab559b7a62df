#!/usr/bin/python3
"""rostest checker: the fault-injection suite. For every node of the table (tests/faults/nodes.yaml) and every
topic or service it takes, it sends the good message once, then every malformed variant that tests/faults/cases.py
generates from the message definition, then the good message again, and asserts that the node is alive, answered
the good message, and (for a node with persistent state) that its state file holds exactly the good evidence.
Every topic the node subscribes and every service it offers at the master (but the logger services every node
has) must be an input of its table entry: a node that gains an input without an entry fails the suite.
A stateful node is killed with SIGKILL halfway through its first input and restarted; nothing it recorded may be
lost. Prints (and writes to $ROS_HOME/faults/table.txt) a table node x input x cases x outcome.

The table is data, not code: see the header of nodes.yaml for its fields."""
import copy
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rosgraph
import rospkg
import rospy
import rostest
import yaml

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
import cases  # noqa: E402
import watch  # noqa: E402

TABLE = os.path.join(os.path.dirname(os.path.realpath(__file__)), "nodes.yaml")
ROWS = []
SHUTDOWN = []


def substitute(value, subs):
    """`{share}`, `{tmp}` in every string of a YAML value."""
    if isinstance(value, str):
        for k, v in subs.items():
            value = value.replace("{%s}" % k, v)
        return value
    if isinstance(value, list):
        return [substitute(v, subs) for v in value]
    if isinstance(value, dict):
        return {k: substitute(v, subs) for k, v in value.items()}
    return value


class Unique:
    """Replaces the placeholder string "$unique" anywhere in a message by a new name each time."""
    count = 0

    @classmethod
    def apply(cls, msg):
        cls.count += 1
        name = "faults-%d" % cls.count
        cls._walk(msg, name)
        return msg

    @classmethod
    def _walk(cls, msg, name):
        for slot in getattr(msg, "__slots__", ()):
            v = getattr(msg, slot)
            if v == "$unique":
                setattr(msg, slot, name)
            elif isinstance(v, list):
                for item in v:
                    cls._walk(item, name)
            else:
                cls._walk(v, name)


class Node:
    """One node under test, started with rosrun so that the suite can kill and restart it."""

    def __init__(self, spec, logdir):
        self.spec = spec
        self.type = spec["node"]
        self.name = spec.get("name", self.type)
        self.log_path = os.path.join(logdir, "%s.log" % self.name)
        self.proc = None

    def start(self):
        for k, v in self.spec.get("params", {}).items():
            rospy.set_param("/%s/%s" % (self.name, k), v)
        cmd = ["rosrun", "objsearch", self.type] + [str(a) for a in self.spec.get("args", [])]
        cmd += ["__name:=%s" % self.name] + ["%s:=%s" % kv for kv in self.spec.get("remap", {}).items()]
        log = open(self.log_path, "a")
        log.write("---- started: %s\n" % " ".join(cmd))
        log.flush()
        self.proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.wait_ready()

    def wait_ready(self):
        ready = self.spec.get("ready")
        deadline = time.time() + float(self.spec.get("ready_timeout", 30))
        if ready and "topic" in ready:
            rospy.wait_for_message(ready["topic"], cases.message_class(ready["type"]),
                                   timeout=max(1.0, deadline - time.time()))
        elif ready and "service" in ready:
            rospy.wait_for_service(ready["service"], timeout=max(1.0, deadline - time.time()))
        else:
            time.sleep(2.0)
        if not self.alive():
            raise AssertionError("%s died while starting (log %s)" % (self.name, self.log_path))

    def alive(self):
        return self.proc is not None and self.proc.poll() is None

    def kill(self, sig=signal.SIGKILL):
        if self.alive():
            os.kill(self.proc.pid, sig)
            self.proc.wait(timeout=10)

    def stop(self):
        """SIGINT, as roslaunch sends it; the seconds it took to exit (SIGKILL after 5 s)."""
        if not self.alive():
            return 0.0
        t0 = time.time()
        os.kill(self.proc.pid, signal.SIGINT)
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.kill(signal.SIGKILL)
        return time.time() - t0


class Answers:
    """Counts the messages on a node's answer topic and keeps the last one."""

    def __init__(self, topic, type_name):
        self.cond = threading.Condition()
        self.count = 0
        self.last = None
        self.sub = rospy.Subscriber(topic, cases.message_class(type_name), self._on, queue_size=100)

    def _on(self, m):
        with self.cond:
            self.count += 1
            self.last = m
            self.cond.notify_all()

    def wait_after(self, count, timeout, expect=None, env=None):
        """The first message after the `count`-th satisfying `expect` (a Python expression over `m`), or None."""
        deadline = time.time() + timeout
        with self.cond:
            while True:
                if self.count > count and (expect is None or eval(expect, {}, dict(env or {}, m=self.last))):
                    return self.last
                left = deadline - time.time()
                if left <= 0:
                    return None
                self.cond.wait(left)

    def wait_quiet(self, quiet, timeout):
        """Waits until no message has arrived for `quiet` seconds (at most `timeout` seconds)."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            count = self.count
            time.sleep(quiet)
            if self.count == count:
                return

    def close(self):
        self.sub.unregister()


def state_entries(state):
    """The set of regex-group tuples of `state["pattern"]` in the node's state file (empty if none)."""
    try:
        with open(state["file"]) as f:
            text = f.read()
    except FileNotFoundError:
        return set()
    return {m if isinstance(m, tuple) else (m,) for m in re.findall(state["pattern"], text)}


def uncovered_inputs(spec, entries):
    """The topics the running node of `spec` subscribes and the services it offers, as the master lists them,
    that are not inputs of its table entry nor of another entry of the same executable in `entries` (a second
    entry may test one input in another mode; the logger services every node offers are not inputs)."""
    name = "/" + spec.get("name", spec["node"])
    _, subscribed, served = rosgraph.Master("/check_faults").getSystemState()
    at_master = {t for t, nodes in subscribed + served if name in nodes}
    at_master -= {name + "/get_loggers", name + "/set_logger_level"}

    def resolve(n):
        return n if n.startswith("/") else name + "/" + n[1:] if n.startswith("~") else "/" + n
    listed = {resolve(i.get("topic") or i["service"])
              for e in entries if e["node"] == spec["node"] for i in e["inputs"]}
    return sorted(at_master - listed)


def good_message(spec, subs):
    """The input's good message: from YAML fields (`good`), or the first message on a topic (`good_from_topic`),
    or a Python factory `module:function` under tests/ (`good_from`)."""
    now = rospy.Time.now()
    if "good_from_topic" in spec:
        return rospy.wait_for_message(spec["good_from_topic"], cases.message_class(spec["type"]), timeout=30)
    if "good_from" in spec:
        module, function = spec["good_from"].split(":")
        sys.path.insert(0, os.path.join(subs["share"], "tests"))
        return getattr(__import__(module), function)()
    if "service" in spec:
        cls = cases.service_class(spec["type"])._request_class
    else:
        cls = cases.message_class(spec["type"])
    return cases.fill(cls(), spec.get("good", {}), now)


class Faults(unittest.TestCase):
    """One test per node of the table."""

    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_faults")
        cls.rosout = watch.Rosout()
        root = rospkg.RosPack().get_path("objsearch")
        cls.logdir = os.path.join(os.environ.get("ROS_HOME", tempfile.gettempdir()), "faults")
        os.makedirs(cls.logdir, exist_ok=True)
        cls.tmp = tempfile.mkdtemp(prefix="faults-", dir=cls.logdir)
        cls.subs = {"share": root, "tmp": cls.tmp}
        with open(TABLE) as f:
            cls.table = substitute(yaml.safe_load(f), cls.subs)

    @classmethod
    def tearDownClass(cls):
        lines = ["%-22s %-26s %6s %9s %11s  %s" % ("node", "input", "cases", "answered", "unanswered", "outcome")]
        for r in ROWS:
            lines.append("%-22s %-26s %6d %9d %11d  %s" % r)
        deaths = sum(1 for r in ROWS if "died" in r[5])
        bad = sum(1 for r in ROWS if "state" in r[5])
        lines.append("faults: %d inputs, %d cases, %d node deaths, %d inputs with corrupted state, %d not ok"
                     % (len(ROWS), sum(r[2] for r in ROWS), deaths, bad, sum(1 for r in ROWS if r[5] != "ok")))
        lines.append("seconds from SIGINT to exit: " + ", ".join("%s %.2f" % s for s in SHUTDOWN))
        text = "\n".join(lines)
        print(text)
        with open(os.path.join(cls.logdir, "table.txt"), "w") as f:
            f.write(text + "\n")

    def run_node(self, spec):
        companions = [Node(c, self.logdir) for c in spec.get("companions", [])]
        node = Node(spec, self.logdir)
        problems_all = []
        result = spec.get("result")
        results = Answers(result["topic"], result["type"]) if result else None
        try:
            for c in companions:
                c.start()
            node.start()
            for missing in uncovered_inputs(spec, self.table["nodes"]):
                problems_all.append("%s: the node takes it, the table has no entry for it" % missing)
                ROWS.append((node.name, missing, 0, 0, 0, "not in the table"))
            for k, spec_in in enumerate(spec["inputs"]):
                restart = spec.get("state") is not None and k == 0
                problems = self.run_input(node, spec, spec_in, restart)
                problems_all += ["%s: %s" % (spec_in.get("topic", spec_in.get("service")), p) for p in problems]
            if results and results.wait_after(0, float(result.get("timeout", 60)), result.get("expect")) is None:
                problems_all.append("no result on %s matching %s (last: %s)"
                                    % (result["topic"], result.get("expect"), results.last))
                ROWS.append((node.name, result["topic"] + " (result)", 0, 0, 0, "no answer"))
        except Exception as e:  # the table shows a node whose run broke off (the test fails with the traceback)
            ROWS.append((node.name, "(run broke off)", 0, 0, 0, "error: %s" % type(e).__name__))
            raise
        finally:
            SHUTDOWN.append((node.name, node.stop()))
            for c in reversed(companions):
                SHUTDOWN.append((c.name, c.stop()))
        self.assertEqual(problems_all, [], "%s (log %s)" % (problems_all, node.log_path))

    def run_input(self, node, spec, spec_in, restart):
        name = spec_in.get("topic") or spec_in.get("service")
        good = good_message(spec_in, self.subs)
        variants = list(cases.variants(good))
        env = {"good": good}
        problems = []
        meaning_problems = []
        answered = unanswered = 0
        wait = float(spec_in.get("case_wait", 0.15))
        state = spec.get("state")

        if "service" in spec_in:
            proxy = rospy.ServiceProxy(spec_in["service"], cases.service_class(spec_in["type"]))
            expect = spec_in.get("answer", {}).get("expect", "True")
            before = state_entries(state) if state else None

            def call(req):
                try:
                    return proxy(req)
                except (rospy.ServiceException, OSError) as e:
                    return e
            for _, req in variants:
                r = call(req)
                if isinstance(r, Exception):
                    unanswered += 1
                else:
                    answered += 1
                if not node.alive():
                    break
            r = call(good)
            if isinstance(r, Exception) or not eval(expect, {}, dict(env, r=r)):
                problems.append("the good request was not answered as expected: %s" % (r,))
            if state and state_entries(state) != before:
                problems.append("state changed: %s -> %s" % (sorted(before), sorted(state_entries(state))))
        else:
            cls = cases.message_class(spec_in["type"])
            pub = rospy.Publisher(name, cls, queue_size=1000)
            def extra(key):
                return [(b["topic"], rospy.Publisher(b["topic"], cases.message_class(b["type"]), queue_size=10),
                         cases.fill(cases.message_class(b["type"])(), b.get("msg", {}), rospy.Time.now()))
                        for b in spec_in.get(key, [])]
            befores, afters = extra("before"), extra("after")
            deadline = time.time() + 10
            while pub.get_num_connections() == 0 and time.time() < deadline:
                time.sleep(0.05)
            ans = spec_in.get("answer", {})
            answers = Answers(ans["topic"], ans["type"]) if "topic" in ans else None
            for topic, p, _ in befores + afters:
                while p.get_num_connections() == 0 and time.time() < deadline:
                    time.sleep(0.05)
            time.sleep(0.5)
            timeout = float(ans.get("timeout", 10))

            def send_good():
                for _, p, m in befores:
                    p.publish(Unique.apply(copy.deepcopy(m)))
                    time.sleep(float(spec_in.get("before_wait", 0.3)))
                count = answers.count if answers else 0
                msg = Unique.apply(copy.deepcopy(good))
                env["good"] = msg
                pub.publish(msg)
                for _, p, m in afters:
                    time.sleep(float(spec_in.get("before_wait", 0.3)))
                    p.publish(Unique.apply(copy.deepcopy(m)))
                if answers and answers.wait_after(count, timeout, ans.get("expect"), env) is None:
                    return "no answer to the good message on %s within %s s" % (ans["topic"], timeout)
                return None

            why = send_good()
            if why:
                problems.append("first " + why)
            half = len(variants) // 2
            for i, (label, msg) in enumerate(variants):
                if restart and i == half:
                    problems += self.kill_and_restart(node, state)
                count = answers.count if answers else 0
                pub.publish(Unique.apply(msg))
                if answers and answers.wait_after(count, wait) is not None:
                    answered += 1
                else:
                    unanswered += 1
                    if not answers:
                        time.sleep(wait)
                if not node.alive():
                    problems.append("died after case %s" % label)
                    break
            if answers:
                # The node has worked off every case before the good message: no answer for `quiet` s (longer
                # than the node takes for one message: a slow node answers its queued cases further apart).
                answers.wait_quiet(float(spec_in.get("quiet", 1.0)), 60.0)
            if "meaning" in spec_in and node.alive():
                meaning_problems = self.run_meaning(node, spec_in, pub, answers, good, send_good)
            if node.alive():
                why = send_good()
                if why:
                    problems.append("last " + why)
            if state and "state" in spec_in:
                want = {tuple(str(x) for x in e) for e in spec_in["state"]}
                got = state_entries(state)
                if got != want:
                    problems.append("state holds %s, the good evidence is %s" % (sorted(got), sorted(want)))
            if answers:
                answers.close()
            pub.unregister()
            for _, p, _ in befores + afters:
                p.unregister()
        if not node.alive():
            problems.insert(0, "node died (exit %s)" % node.proc.returncode)
        outcome = "ok" if not problems else "; ".join(
            ("died" if "died" in p else "state" if "state" in p else "no answer" if "answer" in p else p)
            for p in problems)
        ROWS.append((node.name, name, len(variants), answered, unanswered, outcome))
        return problems + meaning_problems

    def run_meaning(self, node, spec_in, pub, answers, good, send_good):
        """The input's semantically malformed cases (`meaning: module:function` of tests/faults/, returning
        (label, message, reason) triples): after each, the node must log a line matching `reason` (the reason it
        refuses the message) and must not answer it. Adds the row "TOPIC (meaning)" to the table (answered: the cases
        answered instead of skipped)."""
        module, function = spec_in["meaning"].split(":")
        triples = getattr(__import__(module), function)(good)
        problems = []
        why = send_good()  # the node has answered everything before: an answer from now on is to a case
        if why:
            problems.append("before the meaning cases " + why)
        silent = 0
        for label, msg, reason in triples:
            t0 = time.time()
            count = answers.count if answers else 0
            pub.publish(Unique.apply(msg))
            pattern = "(?i)" + self.rosout.of("/" + node.name) + ".*(?:%s)" % reason
            line = self.rosout.lines.wait_for(pattern, float(spec_in.get("meaning_wait", 10)), t0)
            if line is None:
                problems.append("case %s: no log line giving the reason (/%s/), it said: %s"
                                % (label, reason, self.rosout.lines.text(t0) or "nothing"))
            time.sleep(0.3)
            if answers and answers.count > count:
                problems.append("case %s: answered (%d detections) instead of skipped"
                                % (label, len(getattr(answers.last, "detections", []))))
            else:
                silent += 1
            if not node.alive():
                problems.append("died after case %s" % label)
                break
        kinds = ["died" if "died" in p else "answered" if "answered" in p else "no answer" if "no answer" in p
                 else "no reason logged" for p in problems]
        outcome = "; ".join(sorted(set(kinds))) or "ok"
        answered = len(triples) - silent
        ROWS.append((node.name, "%s (meaning)" % spec_in.get("topic"), len(triples), answered, silent, outcome))
        return problems

    def kill_and_restart(self, node, state):
        """SIGKILL the node, restart it; what its state file held must still be there and load."""
        before = state_entries(state)
        node.kill(signal.SIGKILL)
        node.start()
        after = state_entries(state)
        if after != before:
            return ["state lost in a SIGKILL restart: %s -> %s" % (sorted(before), sorted(after))]
        return []


def test_every_node_of_the_package_is_in_the_table(self):
    """Every executable of lib/objsearch (the installed nodes) has a table entry or a reason in without_inputs."""
    lib = os.path.join(self.subs["share"], "..", "..", "lib", "objsearch")
    installed = {f for f in os.listdir(lib) if os.access(os.path.join(lib, f), os.X_OK)}
    listed = {n["node"] for n in self.table["nodes"]} | set(self.table.get("without_inputs", {}))
    self.assertTrue(installed, "no node in %s" % lib)
    self.assertEqual(sorted(installed - listed), [], "nodes of %s with no entry in %s" % (lib, TABLE))


def _add_tests():
    Faults.test_00_every_node_of_the_package_is_in_the_table = test_every_node_of_the_package_is_in_the_table
    with open(TABLE) as f:
        table = yaml.safe_load(f)
    for i, spec in enumerate(table["nodes"]):
        name = spec.get("name", spec["node"])

        def test(self, i=i):
            self.run_node(self.table["nodes"][i])
        setattr(Faults, "test_%02d_%s" % (i + 1, name), test)


_add_tests()

if __name__ == "__main__":
    rostest.rosrun("objsearch", "check_faults", Faults, sys.argv)
