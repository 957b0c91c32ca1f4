"""The dashboard in a real browser: a dronerl-learner (configs/smoke.yaml, run long) with two
real dronerl-workers and one fake worker whose hello plants <script> and an <img onerror> in
its host name, the page (GET /) loaded in Debian's headless chromium and read through the
DevTools protocol (devtools_client.py). Checks, through the DOM:
  - the page's env-steps figure rises (the page polls /status.json);
  - the charts drew metrics.csv's rows;
  - the planted host name shows as text, and neither planted script ran;
  - a worker killed mid-run (SIGKILL) shows as dead.
The browser opens the address `dronerl status --open` prints. The test saves a screenshot (the artefact: SHOT_PATH). Exits 77 only where chromium is missing or
cannot start here, saying why.

usage: dashboard_browser_test.py SOURCE_DIR BIN_DIR SHOT_PATH"""

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from devtools_client import DevToolsError, DevToolsPage  # noqa: E402

PLANTED_HOST = "<script>window.__planted=1</script><img src=x onerror=\"window.__planted=2\">"


def wait_for(what, predicate, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.2)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")


def read_endpoints(run_dir):
    try:
        with open(os.path.join(run_dir, "endpoints.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def protocol_version(source_dir):
    """PROTOCOL_VERSION_CURRENT as proto/wire.proto declares it."""
    text = open(os.path.join(source_dir, "proto", "wire.proto")).read()
    return int(re.search(r"PROTOCOL_VERSION_CURRENT\s*=\s*(\d+);", text).group(1))


def fake_hello(control_endpoint, version):
    """Sends one hello (proto/wire.proto Envelope{protocol_version, hello{host, pid, role eval,
    envs 1}}, encoded by hand) from a DEALER socket; the fake never heartbeats, so the learner
    drops it after heartbeat_liveness intervals. Returns the socket (keep it open)."""
    import zmq  # python3-zmq, from deploy/install-deps.sh

    def varint(n):
        out = b""
        while True:
            b = n & 0x7F
            n >>= 7
            out += bytes([b | (0x80 if n else 0)])
            if not n:
                return out

    host = PLANTED_HOST.encode()
    hello = b"\x0a" + varint(len(host)) + host + b"\x10" + varint(os.getpid()) + b"\x18\x02\x20\x01"
    envelope = b"\x08" + varint(version) + b"\x12" + varint(len(hello)) + hello
    s = zmq.Context.instance().socket(zmq.DEALER)
    s.setsockopt(zmq.LINGER, 0)
    s.connect(control_endpoint)
    s.send(envelope)
    return s


def start_chromium(url, profile):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        print("SKIP: chromium is not installed (deploy/install-deps.sh installs it)")
        sys.exit(77)
    # --no-sandbox: the tests run as root in CI's container, where chromium's sandbox cannot
    # start; the page is our own and loopback only.
    browser = subprocess.Popen(
        [chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
         "--no-first-run", "--no-default-browser-check", "--hide-scrollbars",
         "--window-size=1280,1150", "--remote-debugging-port=0", f"--user-data-dir={profile}",
         url],
        stdout=subprocess.DEVNULL, stderr=open(os.path.join(profile, "..", "chromium.log"), "w"))
    port_file = os.path.join(profile, "DevToolsActivePort")
    deadline = time.monotonic() + 30
    while not os.path.exists(port_file) or os.path.getsize(port_file) == 0:
        if browser.poll() is not None or time.monotonic() > deadline:
            with open(os.path.join(profile, "..", "chromium.log")) as f:
                log = f.read()[-600:]
            browser.kill()
            print(f"SKIP: chromium cannot start here (exit {browser.poll()}): {log}")
            sys.exit(77)
        time.sleep(0.1)
    with open(port_file) as f:
        port = int(f.readline())
    pages = wait_for("chromium's page target", lambda: [
        t for t in json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=5))
        if t.get("type") == "page"], 20)
    return browser, DevToolsPage(pages[0]["webSocketDebuggerUrl"])


def main():
    source_dir, bin_dir, shot_path = sys.argv[1:4]
    scratch = tempfile.mkdtemp(prefix="dronerl-dashboard-")
    run_dir = os.path.join(scratch, "run")
    profile = os.path.join(scratch, "profile")
    os.makedirs(profile)
    procs = []
    page = None
    t0 = time.monotonic()
    try:
        learner = subprocess.Popen(
            [os.path.join(bin_dir, "dronerl-learner"), "--config",
             os.path.join(source_dir, "configs", "smoke.yaml"), "--run-dir", run_dir,
             "--set", "train.total_env_steps=1000000000", "--set", "train.max_wall_s=120"],
            stdout=subprocess.DEVNULL, stderr=open(os.path.join(scratch, "learner.log"), "w"))
        procs.append(learner)
        endpoints = wait_for("the learner's endpoints.json", lambda: read_endpoints(run_dir), 30)
        workers = [subprocess.Popen(
            [os.path.join(bin_dir, "dronerl-worker"), "--learner", endpoints["control"]],
            stdout=subprocess.DEVNULL, stderr=open(os.path.join(scratch, f"worker{i}.log"), "w"))
            for i in range(2)]
        procs += workers
        fake = fake_hello(endpoints["control"], protocol_version(source_dir))
        base = endpoints["metrics"].rsplit("/", 1)[0]
        # The browser opens what `dronerl status --open` prints.
        opened = subprocess.run([os.path.join(bin_dir, "dronerl"), "status", "--run-dir", run_dir,
                                 "--open"], capture_output=True, text=True, timeout=30)
        if opened.returncode != 0 or opened.stdout.strip() != base + "/":
            raise AssertionError(f"dronerl status --open printed {opened.stdout!r} "
                                 f"{opened.stderr!r}, not {base}/")

        browser, page = start_chromium(opened.stdout.strip(), profile)
        procs.append(browser)

        def steps():
            return page.evaluate(
                "Number((document.getElementById('env-steps') || {dataset: {}}).dataset.value || 0)")

        first = wait_for("the page's env steps figure above 0", steps, 30)
        later = wait_for("the page's env steps figure to rise", lambda: steps() > first and steps(), 20)
        print(json.dumps({"page_env_steps_first": first, "page_env_steps_later": later}))
        wait_for("the charts to draw metrics.csv's rows",
                 lambda: page.evaluate("document.querySelector('#chart-steps path.line') !== null"
                                       " && document.querySelector('#chart-steps path.line')"
                                       ".getAttribute('d').length > 0"), 20)

        hosts = wait_for("the planted worker in the page's table", lambda: [
            h for h in page.evaluate(
                "[...document.querySelectorAll('#workers td.host')].map(td => td.textContent)")
            if "<script>" in h], 20)
        if hosts[0] != PLANTED_HOST:
            raise AssertionError(f"the planted host shows as {hosts[0]!r}, not as its text")
        planted = page.evaluate("[window.__planted === undefined, "
                                "document.querySelectorAll('#workers script, #workers img').length]")
        if planted != [True, 0]:
            raise AssertionError(f"the planted host name was parsed as HTML: {planted}")

        # The first real worker is killed mid-run; its row must turn dead (heartbeat_liveness
        # 6 x 500 ms), the other's stay alive.
        status = json.load(urllib.request.urlopen(base + "/status.json", timeout=5))
        victim = next(w["id"] for w in status["workers"] if w["pid"] == workers[0].pid)
        survivor = next(w["id"] for w in status["workers"] if w["pid"] == workers[1].pid)
        workers[0].send_signal(signal.SIGKILL)
        workers[0].wait()
        row = "document.querySelector('#workers tr[data-worker-id=\"%d\"]')"

        def row_state(worker_id):
            return page.evaluate(f"({row % worker_id}) ? ({row % worker_id}).className + '|' + "
                                 f"({row % worker_id}).querySelector('td.alive-cell').textContent"
                                 " : ''")
        dead = wait_for("the killed worker's row to show dead",
                        lambda: row_state(victim).startswith("dead|") and row_state(victim), 20)
        alive = row_state(survivor)
        print(json.dumps({"killed_worker_row": dead, "survivor_row": alive}))
        if not alive.startswith("alive|"):
            raise AssertionError(f"the surviving worker's row is {alive!r}")
        time.sleep(1.5)  # one more refresh, so the shot shows the charts' newest rows
        os.makedirs(os.path.dirname(os.path.abspath(shot_path)), exist_ok=True)
        page.screenshot(shot_path)
        print(json.dumps({"screenshot": shot_path, "bytes": os.path.getsize(shot_path),
                          "test_s": round(time.monotonic() - t0, 1)}))
        fake.close()
        return 0
    except (AssertionError, DevToolsError) as e:
        print("FAIL:", e)
        for name in ("learner.log", "chromium.log"):
            path = os.path.join(scratch, name)
            if os.path.exists(path):
                with open(path) as f:
                    print(f"--- {name} (tail)\n" + f.read()[-1500:])
        return 1
    finally:
        if page is not None:
            page.close()
        for p in reversed(procs):
            if p.poll() is None:
                p.kill()
            p.wait()
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
