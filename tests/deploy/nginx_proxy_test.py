#!/usr/bin/env python3
"""docker/nginx.conf for real: Debian's nginx with that file (its listen address, upstream and file
paths swapped for the test's, nothing else) in front of a real flatcutd on loopback. Checks that a job
goes through the proxy, that an oversized body is refused by nginx before flatcutd sees it, and that
clients trickling their headers are cut off while the service stays responsive.

Usage: nginx_proxy_test.py FLATCUTD NGINX
"""
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tests", "clients"))  # with_server
sys.path.insert(0, os.path.join(ROOT, "clients", "python"))
from with_server import start_daemon  # noqa: E402


def free_port():
    """A port free now, for nginx, which cannot report one it picked itself (flatcutd can: --port 0). If
    another process takes it first, nginx exits at start and the test says so."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]
from flatcut_client import Client  # noqa: E402

DAEMON, NGINX = sys.argv[1], sys.argv[2]
del sys.argv[1:3]  # the rest is unittest's


def replace_once(text, old, new):
    """The conf as the test runs it; each swap must match exactly once, so a changed conf fails here."""
    count = text.count(old)
    if count != 1:
        raise AssertionError(f"docker/nginx.conf: expected '{old}' once, found it {count} times")
    return text.replace(old, new)


def conf_for_test(folder, flatcutd_port, proxy_port):
    with open(os.path.join(ROOT, "docker", "nginx.conf")) as f:
        conf = f.read()
    conf = replace_once(conf, "set $flatcutd flatcutd:8080;", f"set $flatcutd 127.0.0.1:{flatcutd_port};")
    conf = replace_once(conf, "listen 80;", f"listen 127.0.0.1:{proxy_port};")
    conf = replace_once(conf, "pid /var/run/nginx.pid;", f"pid {folder}/nginx.pid;")
    conf = replace_once(conf, "access_log /dev/stdout;", f"access_log {folder}/access.log;")
    # Debian's build keeps its temporary files under /var/lib/nginx; the test's go in its folder.
    temp = "".join(f"  {kind}_temp_path {folder}/{kind};\n" for kind in ("client_body", "proxy", "fastcgi", "uwsgi", "scgi"))
    conf = replace_once(conf, "http {\n", "http {\n" + temp)
    return conf


def status_of(answer):
    match = re.match(rb"HTTP/1\.[01] (\d{3})", answer)
    return int(match.group(1)) if match else None


class NginxProxyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="flatcut-nginx-")
        os.chmod(cls.folder, 0o777)  # nginx's workers run as nobody when the test runs as root
        data = os.path.join(cls.folder, "data")
        os.mkdir(data)
        cls.daemon, cls.direct_url = start_daemon(DAEMON, ["--workers", "1", "--list-jobs", "1"], data)
        cls.proxy_port = free_port()
        conf = os.path.join(cls.folder, "nginx.conf")
        with open(conf, "w") as f:
            f.write(conf_for_test(cls.folder, cls.direct_url.rsplit(":", 1)[1], cls.proxy_port))
        with open(os.path.join(cls.folder, "nginx.err"), "wb") as log:
            cls.nginx = subprocess.Popen([NGINX, "-e", "stderr", "-p", cls.folder, "-c", conf, "-g", "daemon off;"], stderr=log)
        cls.url = f"http://127.0.0.1:{cls.proxy_port}"
        deadline = time.monotonic() + 10
        while True:
            try:
                with urllib.request.urlopen(cls.url + "/healthz", timeout=1) as answer:
                    if answer.status == 200:
                        break
            except OSError:
                if cls.nginx.poll() is not None or time.monotonic() > deadline:
                    with open(os.path.join(cls.folder, "nginx.err")) as f:
                        raise RuntimeError("nginx did not start: " + f.read())
                time.sleep(0.1)

    @classmethod
    def tearDownClass(cls):
        for process in (cls.nginx, cls.daemon):
            process.terminate()
            process.wait(timeout=30)
        shutil.rmtree(cls.folder, ignore_errors=True)

    def exchange(self, request, timeout=10):
        with socket.create_connection(("127.0.0.1", self.proxy_port), timeout=timeout) as s:
            s.sendall(request)
            answer = b""
            while True:
                chunk = s.recv(65536)
                if not chunk:
                    return answer
                answer += chunk
                if b"\r\n\r\n" in answer and b"Connection: close" in answer:
                    return answer

    def test_a_job_goes_through_the_proxy(self):
        client = Client(self.url)
        job = client.submit_file(os.path.join(ROOT, "tests", "data", "cow.obj"), units="mm")
        client.wait(job["id"], timeout=120)
        result = client.result(job["id"])
        self.assertEqual(len(result["pattern"]["faces"]), 5804)
        self.assertGreater(len(result["seams"]["paths"]), 0)
        self.assertIn(b"<svg", client.result(job["id"], format="svg"))
        # The problem documents of flatcutd come through unchanged.
        with self.assertRaises(Exception) as refused:
            client.submit_arrays([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 7]])
        self.assertEqual(refused.exception.code, "invalid-mesh")

    def test_an_oversized_body_is_refused_by_nginx(self):
        before = self.refusals_by_flatcutd()
        # 65 MiB announced: nginx answers 413 from the header alone, without reading the body.
        answer = self.exchange(b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n"
                               b"Content-Length: 68157440\r\n\r\nv 0 0 0\n")
        self.assertEqual(status_of(answer), 413)
        self.assertIn(b"nginx", answer)  # nginx's own page, not flatcutd's problem+json
        self.assertEqual(self.refusals_by_flatcutd(), before)

    def test_slow_header_clients_are_cut_off_and_the_service_stays_responsive(self):
        trickling = []
        for _ in range(20):
            s = socket.create_connection(("127.0.0.1", self.proxy_port), timeout=30)
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
            trickling.append(s)
        cut_off = []

        def trickle(s):
            started = time.monotonic()
            try:
                for _ in range(60):  # a header byte every half second: 30 s if nobody stops it
                    s.sendall(b"X")
                    time.sleep(0.5)
            except OSError:
                pass
            cut_off.append(time.monotonic() - started)

        threads = [threading.Thread(target=trickle, args=(s,)) for s in trickling]
        for t in threads:
            t.start()
        # Meanwhile the service answers at once, through the proxy and directly.
        for url in (self.url, self.direct_url):
            started = time.monotonic()
            with urllib.request.urlopen(url + "/v1/jobs?limit=1", timeout=5) as answer:
                self.assertEqual(answer.status, 200)
            self.assertLess(time.monotonic() - started, 1.0)
        for t in threads:
            t.join(timeout=40)
        for s in trickling:
            s.close()
        self.assertEqual(len(cut_off), 20)
        # client_header_timeout is 10 s: each was cut off then (a write fails a moment after the close).
        self.assertLess(max(cut_off), 15.0)
        self.assertGreater(min(cut_off), 8.0)

    def refusals_by_flatcutd(self):
        """How many 413s flatcutd itself has answered."""
        with urllib.request.urlopen(self.direct_url + "/metrics", timeout=5) as answer:
            metrics = answer.read().decode()
        return sum(float(line.split()[-1]) for line in metrics.splitlines() if line.startswith('flatcut_http_responses_total{status="413"}'))


if __name__ == "__main__":
    unittest.main(verbosity=2)
