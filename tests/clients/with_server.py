#!/usr/bin/env python3
"""Runs a command against a real flatcutd: starts the daemon on a free loopback port with a temporary
data folder, waits for /healthz, runs the command with FLATCUT_URL (and FLATCUT_PORT) set, then stops the
daemon and removes the folder. The command's exit status is this script's.

Usage: with_server.py FLATCUTD [DAEMON FLAGS...] -- COMMAND [ARGS...]
"""
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_daemon(daemon, flags, data_dir):
    """Starts flatcutd and returns (process, url) once it answers /healthz."""
    for _ in range(5):  # another process may take the port between free_port() and bind
        port = free_port()
        with open(os.path.join(data_dir, "flatcutd.log"), "ab") as log:  # the child keeps its own copy
            process = subprocess.Popen([daemon, "--port", str(port), "--data-dir", data_dir, *flags],
                                       stdout=subprocess.DEVNULL, stderr=log)
        url = f"http://127.0.0.1:{port}"
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline and process.poll() is None:
            try:
                with urllib.request.urlopen(url + "/healthz", timeout=1) as answer:
                    if answer.status == 200:
                        return process, url
            except OSError:
                time.sleep(0.05)
        process.kill()
        process.wait()
    raise SystemExit(f"flatcutd did not start; its log: {data_dir}/flatcutd.log")


def main():
    if "--" not in sys.argv:
        raise SystemExit(__doc__)
    split = sys.argv.index("--")
    daemon, flags, command = sys.argv[1], sys.argv[2:split], sys.argv[split + 1:]
    data_dir = tempfile.mkdtemp(prefix="flatcut-clients-")
    process = None
    try:
        process, url = start_daemon(daemon, flags, data_dir)
        env = dict(os.environ, FLATCUT_URL=url, FLATCUT_PORT=url.rsplit(":", 1)[1])
        status = subprocess.call(command, env=env)
        if process.poll() is not None:
            print(f"flatcutd exited during the test (status {process.returncode})", file=sys.stderr)
            status = status or 1
        return status
    finally:
        if process and process.poll() is None:
            process.terminate()
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
        if os.environ.get("FLATCUT_KEEP_DATA"):
            print(f"data and log kept in {data_dir}", file=sys.stderr)
        else:
            shutil.rmtree(data_dir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
