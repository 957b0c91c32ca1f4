#!/usr/bin/env python3
"""Asks a dronerl learner for its status once, the Lazy Pirate way: one REQ, a time-out, no
retry on the same socket. Prints the JSON and exits 0, or exits 1 when no answer came.
docs/operations.md's "any ZeroMQ client" in a few lines; the tests use it beside `dronerl status`.

    status_probe.py ENDPOINT_OR_RUN_DIR [TIMEOUT_MS]
"""
import json
import os
import sys

import zmq

target = sys.argv[1]
timeout_ms = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
if os.path.isdir(target):
    with open(os.path.join(target, "endpoints.json")) as f:
        target = json.load(f)["status"]
context = zmq.Context()
socket = context.socket(zmq.REQ)
socket.setsockopt(zmq.LINGER, 0)
socket.setsockopt(zmq.RCVTIMEO, timeout_ms)
socket.connect(target)
socket.send(b"status")
try:
    print(socket.recv().decode())
except zmq.Again:
    sys.exit(1)
finally:
    socket.close()
    context.term()
