#!/usr/bin/env python3
"""How long headless Chromium takes to draw a report page: the same flags as the browser test
(crates/trimule-cli/tests/cli/report_browser.rs), driven by chromedriver over WebDriver with
the standard library only. Each run opens the page in a fresh session and prints the page's
own navigation timing (read, parsed and its scripts run, loaded) and the first frame painted
after the load (two animation frames after it), all in ms from the navigation's start, and
the size of the file. Timed here, never in a test: a shared machine's figures are not the page's.

    draw_time.py REPORT.html [RUNS]
"""

import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

# The flags the browser test runs Chromium with.
FLAGS = (
    (Path(__file__).resolve().parents[2] / "crates/trimule-cli/tests/cli/chromium_flags.txt")
    .read_text()
    .split()
)

# Two animation frames after the load event: the first runs before the frame that shows the
# loaded page is painted, the second after it.
PAINTED = """
const done = arguments[arguments.length - 1];
requestAnimationFrame(() => requestAnimationFrame(() => {
  const n = performance.getEntriesByType('navigation')[0];
  done([n.responseEnd, n.domInteractive, n.loadEventEnd, performance.now()]);
}));
"""


def call(port, method, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(
        f"http://127.0.0.1:{port}{path}", data=data, method=method,
        headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=300) as response:
        return json.load(response)["value"]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    page = os.path.abspath(sys.argv[1])
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    browser = os.environ.get("TRIMULE_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    driver = os.environ.get("TRIMULE_CHROMEDRIVER") or shutil.which("chromedriver")
    if not browser or not driver:
        sys.exit("needs chromium and chromedriver (apt-get install -y chromium chromium-driver)")
    port = free_port()
    child = subprocess.Popen([driver, f"--port={port}"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(300):
            try:
                if call(port, "GET", "/status")["ready"]:
                    break
            except OSError:
                pass
            time.sleep(0.1)
        print(f"{page}: {os.path.getsize(page) / 1e6:.2f} MB")
        print(f"{'run':>3} {'read':>8} {'parsed':>8} {'loaded':>8} {'painted':>8}  (ms from the navigation's start)")
        for run in range(runs):
            with tempfile.TemporaryDirectory() as profile:
                caps = {"capabilities": {"alwaysMatch": {
                    "browserName": "chrome",
                    "goog:chromeOptions": {"binary": browser, "args": FLAGS + [f"--user-data-dir={profile}"]},
                }}}
                session = call(port, "POST", "/session", caps)["sessionId"]
                try:
                    call(port, "POST", f"/session/{session}/url", {"url": "file://" + page})
                    read, parsed, loaded, painted = call(
                        port, "POST", f"/session/{session}/execute/async", {"script": PAINTED, "args": []})
                    print(f"{run + 1:>3} {read:8.0f} {parsed:8.0f} {loaded:8.0f} {painted:8.0f}")
                finally:
                    call(port, "DELETE", f"/session/{session}")
    finally:
        child.kill()
        child.wait()


if __name__ == "__main__":
    main()
