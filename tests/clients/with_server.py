#!/usr/bin/env python3
"""Runs a command against a real flatcutd: starts the daemon on a loopback port it picks itself, with a
temporary data folder, waits for /healthz, runs the command with FLATCUT_URL (and FLATCUT_PORT) set,
then stops the daemon and removes the folder. FLATCUT_TEST_HOLD_FILE names the daemon's
--test-hold-file: while the command keeps that file, every job the daemon starts waits running; and
FLATCUT_DAEMON the daemon, for tests that start one of their own. The command's exit status is this script's.

Usage: with_server.py FLATCUTD [DAEMON FLAGS...] -- COMMAND [ARGS...]
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request


def reported_port(log_path):
    """The port in flatcutd's "listening" log line, or None before that line is written."""
    with open(log_path, "rb") as log:
        for line in log:
            try:
                event = json.loads(line)
            except ValueError:
                continue
            if event.get("event") == "listening":
                return event["port"]
    return None


def start_daemon(daemon, flags, data_dir):
    """Starts flatcutd on a port it picks itself (--port 0, reported in its log) and returns
    (process, url) once it answers /healthz. Raises SystemExit with the log if it exits or does not
    answer within 20 s."""
    log_path = os.path.join(data_dir, "flatcutd.log")
    with open(log_path, "ab") as log:  # the child keeps its own copy
        process = subprocess.Popen([daemon, "--port", "0", "--data-dir", data_dir, *flags], stdout=subprocess.DEVNULL, stderr=log)
    deadline = time.monotonic() + 20
    port = None
    while time.monotonic() < deadline and process.poll() is None:
        port = port or reported_port(log_path)
        if port:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=1) as answer:
                    if answer.status == 200:
                        return process, f"http://127.0.0.1:{port}"
            except OSError:
                pass
        time.sleep(0.05)
    process.kill()
    process.wait()
    with open(log_path, errors="replace") as log:
        raise SystemExit(f"flatcutd did not answer /healthz within 20 s (exit status {process.returncode}); its log:\n{log.read()}")


def main():
    if "--" not in sys.argv:
        raise SystemExit(__doc__)
    split = sys.argv.index("--")
    daemon, flags, command = sys.argv[1], sys.argv[2:split], sys.argv[split + 1:]
    data_dir = tempfile.mkdtemp(prefix="flatcut-clients-")
    process = None
    try:
        hold_file = os.path.join(data_dir, "hold-jobs")
        process, url = start_daemon(daemon, ["--test-hold-file", hold_file, *flags], data_dir)
        env = dict(os.environ, FLATCUT_URL=url, FLATCUT_PORT=url.rsplit(":", 1)[1], FLATCUT_TEST_HOLD_FILE=hold_file,
                   FLATCUT_DAEMON=daemon)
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
