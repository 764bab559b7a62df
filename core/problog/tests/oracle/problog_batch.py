"""Runs ProbLog 2.3.0 on many files in one process (the Python import costs more than most programs).

Reads one file path per line on stdin; prints one JSON object per line on stdout:
{"path": ..., "ok": true, "probs": {atom: probability}, "text": <what `problog FILE` prints>}
or {"path": ..., "ok": false, "error": <ProbLog's error message>}.
Usage: python problog_batch.py [timeout_seconds]
"""
import json
import signal
import sys

from problog.errors import process_error
from problog.evaluator import SemiringProbability
from problog.tasks.probability import argparser, execute
from problog.util import format_dictionary


class Timeout(Exception):
    pass


def on_alarm(signum, frame):
    raise Timeout()


def main():
    timeout = int(sys.argv[1]) if len(sys.argv) > 1 else 60
    signal.signal(signal.SIGALRM, on_alarm)
    for line in sys.stdin:
        path = line.rstrip("\n")
        if not path:
            continue
        signal.alarm(timeout)
        try:
            # Exactly the arguments `problog FILE` passes.
            args = argparser().parse_args([path])
            kwargs = vars(args)
            kwargs.pop("filenames", None)
            ok, res = execute(path, args.koption, SemiringProbability(), **kwargs)
            if ok:
                probs = {str(k): float(v) for k, v in res.items()}
                out = {"path": path, "ok": True, "probs": probs, "text": format_dictionary(res) + "\n"}
            else:
                if isinstance(res, Timeout):
                    out = {"path": path, "ok": False, "error": "timeout", "timeout": True}
                else:
                    out = {"path": path, "ok": False, "error": str(process_error(res))}
        except Timeout:
            out = {"path": path, "ok": False, "error": "timeout", "timeout": True}
        finally:
            signal.alarm(0)
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
