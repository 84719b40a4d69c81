#!/usr/bin/python3
"""Runs a command and writes its user, system and wall seconds to a file.

usage: rusage.py OUT COMMAND [ARGS...]

OUT gets one line "USER SYS WALL s cpu" with microsecond resolution (from
getrusage of the child), where /usr/bin/time rounds to 0.01 s: a benchmark
window of half a second would lose up to 2 % to that rounding. Exits with the
command's status.
"""
import resource
import subprocess
import sys
import time

if len(sys.argv) < 3:
    sys.exit(__doc__)
start = time.monotonic()
status = subprocess.call(sys.argv[2:])
wall = time.monotonic() - start
use = resource.getrusage(resource.RUSAGE_CHILDREN)
with open(sys.argv[1], "w") as out:
    out.write(f"{use.ru_utime:.6f} {use.ru_stime:.6f} {wall:.6f} s cpu\n")
sys.exit(status)
