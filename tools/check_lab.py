"""Check that ``make lab`` starts JupyterLab and serves it, then stop it cleanly.

    python tools/check_lab.py [--timeout 60] [--make make]

Starts ``make lab`` from the repository's root with ``LAB_ARGS`` for a free port on
127.0.0.1, no browser and a fresh random token, fetches ``/lab`` over HTTP until it answers
200 (and checks that without the token it does not), then stops the server through its REST
API (``POST /api/shutdown``) and waits for ``make`` to exit; only if that fails does it
terminate the process group it started. Exit status 0 when all went well; otherwise the
reason and the end of the server's log.
"""

from __future__ import annotations

import argparse
import os
import secrets
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def status(url: str, method: str = "GET", timeout: float = 5.0) -> int:
    """The HTTP status of ``url`` (redirects are not followed)."""

    class NoRedirect(urllib.request.HTTPRedirectHandler):
        def redirect_request(self, *args, **kwargs):
            return None

    opener = urllib.request.build_opener(NoRedirect)
    request = urllib.request.Request(url, method=method, data=b"" if method == "POST" else None)
    try:
        with opener.open(request, timeout=timeout) as response:
            return response.status
    except urllib.error.HTTPError as error:
        return error.code


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds to wait for /lab (default 60)")
    parser.add_argument("--make", default=os.environ.get("MAKE", "make"), help="the make program")
    args = parser.parse_args(argv)

    port, token = free_port(), secrets.token_hex(16)
    base = f"http://127.0.0.1:{port}"
    lab_args = f"--no-browser --ip=127.0.0.1 --port={port} --ServerApp.port_retries=0 --IdentityProvider.token={token}"
    command = [args.make, "--no-print-directory", "-C", str(ROOT), "lab", f"LAB_ARGS={lab_args}"]
    log = tempfile.NamedTemporaryFile("w+", prefix="check_lab_", suffix=".log", delete=False)
    print(f"starting: make lab LAB_ARGS=\"{lab_args.replace(token, '<token>')}\"", flush=True)
    start = time.monotonic()
    # A session of its own, so that only what this script started can be stopped as a group.
    server = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                              start_new_session=True)

    def fail(reason):
        log.flush()
        tail = Path(log.name).read_text(errors="replace").splitlines()[-30:]
        print(f"check_lab: {reason}\n--- end of the server's log ({log.name}):\n" + "\n".join(tail), file=sys.stderr)
        return 1

    try:
        answered = None
        while time.monotonic() - start < args.timeout:
            if server.poll() is not None:
                return fail(f"make lab exited with status {server.returncode} before /lab answered")
            try:
                answered = status(f"{base}/lab?token={token}")
            except (urllib.error.URLError, ConnectionError, socket.timeout):
                answered = None
            if answered == 200:
                break
            time.sleep(0.5)
        if answered != 200:
            return fail(f"/lab did not answer 200 within {args.timeout:.0f} s (last answer: {answered})")
        up = time.monotonic() - start
        print(f"/lab answered 200 after {up:.1f} s", flush=True)
        anonymous = status(f"{base}/api/contents")
        if anonymous not in (302, 401, 403):
            return fail(f"/api/contents without the token answered {anonymous}, expected a refusal")
        print(f"without the token, /api/contents answers {anonymous}", flush=True)
        contents = status(f"{base}/api/contents/00_overview.ipynb?content=0&token={token}")
        print(f"the server's root is notebooks/: /api/contents/00_overview.ipynb answers {contents}", flush=True)
        if contents != 200:
            return fail("the overview notebook is not at the server's root")

        stop = time.monotonic()
        answered = status(f"{base}/api/shutdown?token={token}", method="POST")
        try:
            code = server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            return fail(f"POST /api/shutdown answered {answered}, but the server was still running 30 s later")
        print(f"stopped by POST /api/shutdown (answered {answered}) in {time.monotonic() - stop:.1f} s; "
              f"make lab exited with status {code}", flush=True)
        if code != 0:
            return fail(f"make lab exited with status {code}")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1):
                return fail(f"port {port} still accepts connections after the shutdown")
        except OSError:
            pass
        return 0
    finally:
        if server.poll() is None:  # only when something above failed: end the group this script started
            os.killpg(server.pid, signal.SIGTERM)
            try:
                server.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(server.pid, signal.SIGKILL)
                server.wait()
        log.close()
        if server.returncode == 0:
            os.unlink(log.name)


if __name__ == "__main__":
    sys.exit(main())
