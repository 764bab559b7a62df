"""What a user sees of a node, for rostest checkers: the terminal output of a process the checker starts (rosrun
or roslaunch, read line by line as it comes) and the log lines nodes send to /rosout. Both keep every line with
the time it arrived, so a checker can ask "did it say X, and when" without knowing how the node is written."""
import os
import re
import signal
import subprocess
import threading
import time

import rospy
from rosgraph_msgs.msg import Log

LEVELS = {Log.DEBUG: "DEBUG", Log.INFO: "INFO", Log.WARN: "WARN", Log.ERROR: "ERROR", Log.FATAL: "FATAL"}


def wait_until(cond, timeout, step=0.1):
    """True as soon as `cond()` is, False after `timeout` seconds."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        if cond():
            return True
        time.sleep(step)
    return bool(cond())


def cpu_seconds(pid):
    """User + system CPU seconds the process `pid` has used so far (from /proc)."""
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def wait_idle(pid, quiet=2.0, timeout=120.0, busy=0.05):
    """Waits until the process `pid` has used less than `busy` CPU seconds over the last `quiet` seconds (it is
    done computing and waits for something); True then, False after `timeout` s or when it ended."""
    deadline = time.time() + timeout
    try:
        samples = [(time.time(), cpu_seconds(pid))]
        while time.time() < deadline:
            time.sleep(0.2)
            now, cpu = time.time(), cpu_seconds(pid)
            samples.append((now, cpu))
            old = [c for t, c in samples if t <= now - quiet]
            if old and cpu - old[-1] < busy:
                return True
    except (FileNotFoundError, ProcessLookupError):
        return False
    return False


class Lines:
    """Timestamped lines, appended by a reader; searched by regular expression."""

    def __init__(self):
        self.lock = threading.Lock()
        self.lines = []  # (time, text)

    def add(self, text):
        with self.lock:
            self.lines.append((time.time(), text))

    def since(self, t0=0.0):
        with self.lock:
            return [(t, s) for t, s in self.lines if t >= t0]

    def find(self, pattern, t0=0.0):
        """The first (time, line) at or after t0 that matches `pattern` (a regex, searched), or None."""
        rx = re.compile(pattern)
        return next(((t, s) for t, s in self.since(t0) if rx.search(s)), None)

    def wait_for(self, pattern, timeout, t0=0.0):
        """Waits up to `timeout` s for a line matching `pattern`; the (time, line) or None."""
        found = []
        wait_until(lambda: found.append(self.find(pattern, t0)) or found[-1] is not None, timeout)
        return found[-1]

    def text(self, t0=0.0):
        return "\n".join(s for _, s in self.since(t0))

    def timed(self, origin):
        """Every line, each after its time in seconds since `origin` (e.g. "+5.1 s  ...")."""
        return "\n".join("%+.1f s  %s" % (t - origin, s) for t, s in self.since())


class Process:
    """A command (rosrun/roslaunch) in its own session, its stdout and stderr merged into `out` (Lines)."""

    def __init__(self, cmd, env=None, cwd=None):
        self.cmd = cmd
        self.out = Lines()
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, cwd=cwd,
                                     start_new_session=True, text=True, errors="replace", bufsize=1)
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.proc.stdout:
            self.out.add(line.rstrip("\n"))

    def alive(self):
        return self.proc.poll() is None

    def stop(self, sig=signal.SIGINT, timeout=10.0):
        """Sends `sig` to the process group, then SIGKILL after `timeout` s; the exit status."""
        if self.alive():
            try:
                os.killpg(self.proc.pid, sig)
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(timeout=10)
            except ProcessLookupError:
                pass
        self.reader.join(timeout=5)
        return self.proc.returncode


class Rosout:
    """Every log line nodes publish on /rosout (subscribe before the node starts to miss nothing), as
    "LEVEL /node: message" in `lines` (Lines)."""

    def __init__(self):
        self.lines = Lines()
        self.sub = rospy.Subscriber("/rosout", Log, self._take, queue_size=1000)

    def _take(self, msg):
        self.lines.add("%s %s: %s" % (LEVELS.get(msg.level, msg.level), msg.name, msg.msg))

    def of(self, node):
        """A regex prefix matching the lines of `node` (e.g. "/semantic_map") at any level."""
        return r"^\w+ %s: " % re.escape(node)

