"""A real dronerl-learner's /metrics against outside peers, over raw sockets: an endless
request line (64 KiB writes, up to 20 s) is cut off within 5 s and the learner's RSS (VmRSS
of /proc/PID/status) grows by at most 64 MiB; a scrape is answered while 300 idle connections
are open; and the status socket and a last scrape still answer. On the cpp-httplib server
this test replaces, the line was never cut off (issue 25: RSS 20 -> 820 MiB in 20 s) and the
scrape beside 300 idle connections got no answer.

usage: metrics_flood_test.py SOURCE_DIR BIN_DIR"""

import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))


def scrape(host, port, timeout=5.0):
    with socket.create_connection((host, port), timeout=timeout) as s:
        s.sendall(b"GET /metrics HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
        got = b""
        while chunk := s.recv(65536):
            got += chunk
        return got.decode()


def main():
    source_dir, bin_dir = sys.argv[1], sys.argv[2]
    run = tempfile.mkdtemp(prefix="dronerl-flood-")
    learner = subprocess.Popen(
        [os.path.join(bin_dir, "dronerl-learner"), "--config",
         os.path.join(source_dir, "configs", "default.yaml"), "--run-dir", run],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    failures = []
    try:
        url = None
        for _ in range(600):
            try:
                with open(os.path.join(run, "endpoints.json")) as f:
                    url = json.load(f)["metrics"]
                break
            except (OSError, ValueError, KeyError):
                time.sleep(0.05)
        if url is None:
            print("the learner wrote no endpoints.json")
            return 1
        host, port = url.split("//")[1].split("/")[0].rsplit(":", 1)
        port = int(port)

        before = peak = rss_kib(learner.pid)
        s = socket.create_connection((host, port))
        s.settimeout(0.2)
        chunk = b"GET /" + b"a" * 65536
        t0, sent, cut_off = time.monotonic(), 0, False
        while time.monotonic() - t0 < 20:
            try:
                sent += s.send(chunk)
            except socket.timeout:
                pass
            except OSError:  # EPIPE or ECONNRESET: the learner closed it
                cut_off = True
                break
            peak = max(peak, rss_kib(learner.pid))
        after_s = time.monotonic() - t0
        s.close()
        peak = max(peak, rss_kib(learner.pid))
        print(json.dumps({"rss_before_mib": before // 1024, "rss_peak_mib": peak // 1024,
                          "sent_kib": sent // 1024, "cut_off": cut_off,
                          "after_s": round(after_s, 2)}))
        if not cut_off or after_s > 5:
            failures.append(f"the endless request line was not cut off ({sent} bytes, {after_s:.1f} s)")
        if peak - before > 64 * 1024:
            failures.append(f"RSS grew {(peak - before) // 1024} MiB")

        idle = [socket.create_connection((host, port)) for _ in range(300)]
        t0 = time.monotonic()
        try:
            text = scrape(host, port)
        except OSError as e:
            text = f"no answer: {e}"
        print(json.dumps({"scrape_beside_300_idle_s": round(time.monotonic() - t0, 3),
                          "status_line": text.split("\r\n", 1)[0]}))
        if not text.startswith("HTTP/1.1 200 OK\r\n") or "dronerl_learner_state{" not in text:
            failures.append("no scrape answered beside 300 idle connections: " + text[:80])
        for c in idle:
            c.close()

        text = scrape(host, port)
        if not text.startswith("HTTP/1.1 200 OK\r\n"):
            failures.append("the last scrape failed: " + text[:80])
        status = subprocess.run([os.path.join(bin_dir, "dronerl"), "status", "--run-dir", run],
                                capture_output=True, text=True, timeout=30)
        if status.returncode != 0:
            failures.append("dronerl status failed: " + status.stderr[-200:])
    finally:
        learner.kill()
        learner.wait()
        shutil.rmtree(run, ignore_errors=True)
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
