"""Tests of the Python client against a real flatcutd at FLATCUT_URL (tests/clients/with_server.py starts
one; ctest runs it with --workers 1, so that a second job waits in the queue). Each test checks what
the service made, not only that it answered."""

import contextlib
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import uuid
import xml.etree.ElementTree as ElementTree

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "clients"))
from curved_patch import curved_patch  # noqa: E402
from flatcut_client import Client, FlatcutError, JobFailed, WaitTimeout  # noqa: E402
from with_server import start_daemon  # noqa: E402

COW = os.path.join(HERE, "..", "..", "tests", "data", "cow.obj")
COW_FACES = 5804
URL = os.environ.get("FLATCUT_URL")
DAEMON = os.environ.get("FLATCUT_DAEMON")


@contextlib.contextmanager
def held_jobs():
    """Every job the daemon starts meanwhile waits running (with_server.py's FLATCUT_TEST_HOLD_FILE), so
    that a test does not depend on how long a job takes."""
    hold_file = os.environ["FLATCUT_TEST_HOLD_FILE"]
    with open(hold_file, "w") as f:
        f.write("held\n")
    try:
        yield
    finally:
        os.remove(hold_file)


def wait_until_held(client, job_id, timeout=60):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        status = client.status(job_id)
        if status["state"] == "running" and status["stage"] == "held":
            return
        time.sleep(0.02)
    raise AssertionError(f"job {job_id} was not held running within {timeout} s: {status}")


@unittest.skipUnless(URL, "FLATCUT_URL is not set (run through tests/clients/with_server.py)")
class ClientTest(unittest.TestCase):
    def setUp(self):
        self.client = Client(URL, timeout=30)

    def test_a_mesh_file_goes_through_and_every_format_reads_back(self):
        stages = []
        job = self.client.submit_file(COW, strategy="auto", units="mm", paper="a4")
        self.assertEqual(job["state"], "queued")
        final = self.client.wait(job["id"], timeout=120, on_progress=lambda s: stages.append(s["state"]))
        self.assertEqual(final["state"], "succeeded")
        self.assertEqual(stages[-1], "succeeded")

        result = self.client.result(job["id"])
        self.assertEqual(result["format"], "flatcut.result/1")
        self.assertGreater(len(result["seams"]["paths"]), 0)
        self.assertEqual(len(result["pattern"]["faces"]), COW_FACES)
        self.assertEqual(result["input"]["file_faces"], COW_FACES)
        self.assertEqual(result["metrics"]["flipped_triangles"], 0)
        self.assertEqual(result["pattern"]["units"], "mm")

        svg = ElementTree.fromstring(self.client.result(job["id"], format="svg"))
        self.assertTrue(svg.tag.endswith("svg"))
        self.assertGreater(len(list(svg.iter("{http://www.w3.org/2000/svg}path"))), 0)
        obj = self.client.result(job["id"], format="obj").decode().splitlines()
        self.assertEqual(sum(line.startswith("f ") for line in obj), COW_FACES)
        self.assertEqual(sum(line.startswith("vt ") for line in obj), len(result["pattern"]["vertices"]))
        dxf = self.client.result(job["id"], format="dxf").decode()
        self.assertIn("0\nSECTION\n2\nENTITIES\n0\nPOLYLINE\n", dxf)
        self.assertTrue(dxf.endswith("0\nEOF\n"))
        aama = self.client.result(job["id"], format="dxf-aama").decode()
        self.assertEqual(aama.count("0\nBLOCK\n"), len(result["pattern"]["pieces"]))  # a block per piece
        self.assertTrue(self.client.result(job["id"], format="pdf").startswith(b"%PDF-"))
        self.assertGreater(len(self.client.result(job["id"], format="protobuf")), 1000)

    def test_arrays_with_parameters(self):
        vertices, faces = curved_patch()
        job = self.client.submit_arrays(vertices, faces, strategy="curvature", units="cm")
        self.client.wait(job["id"], timeout=60)
        result = self.client.result(job["id"])
        self.assertEqual(result["params"]["strategy"], "curvature")
        self.assertEqual(result["pattern"]["units"], "cm")
        self.assertEqual(len(result["pattern"]["faces"]), len(faces))
        # A bump with its rim as the boundary flattens in one piece with little stretch.
        self.assertEqual(result["pattern"]["pieces"][0]["faces"], len(faces))
        self.assertLess(result["metrics"]["area_distortion"], 0.05)

    def test_the_strain_bound_goes_through_and_every_piece_is_reported_against_it(self):
        vertices, faces = curved_patch()
        job = self.client.submit_arrays(vertices, faces, max_strain=0.02, strain_quantile=0.9, max_cuts=5)
        self.client.wait(job["id"], timeout=60)
        result = self.client.result(job["id"])
        params = result["params"]
        self.assertEqual((params["strategy"], params["max_strain"], params["strain_quantile"], params["max_cuts"]),
                         ("strain", 0.02, 0.9, 5))
        self.assertLessEqual(result["flattening"]["strain_cuts"], 5)
        pieces = result["flattening"]["pieces"]
        self.assertEqual(len(pieces), len(result["pattern"]["pieces"]))
        for piece in pieces:
            strain = piece["strain"]
            self.assertIn(strain["status"], ("converged", "iteration-cap", "bound-not-met", "solver-failed"))
            self.assertEqual(strain["status"] == "converged", strain["at_quantile"] <= 0.02)
            self.assertLessEqual(strain["at_quantile"], strain["largest"])
        converged = all(p["strain"]["status"] == "converged" for p in pieces)
        self.assertEqual(result["verdict"]["good"], converged and result["metrics"]["area_distortion"] <= 1)
        self.assertEqual(result["verdict"]["good"], not result["verdict"]["problems"])

    def test_a_retry_with_the_same_key_returns_the_first_job(self):
        vertices, faces = curved_patch()
        key = str(uuid.uuid4())
        first = self.client.submit_arrays(vertices, faces, idempotency_key=key)
        again = self.client.submit_arrays(vertices, faces, idempotency_key=key)
        self.assertEqual(first["id"], again["id"])
        with self.assertRaises(FlatcutError) as refused:
            self.client.submit_arrays(vertices, faces[:-1], idempotency_key=key)
        self.assertEqual(refused.exception.status, 422)
        self.assertIn(key, refused.exception.detail)
        self.client.wait(first["id"], timeout=60)

    def test_errors_carry_the_services_code_and_detail(self):
        with self.assertRaises(FlatcutError) as bad_mesh:
            self.client.submit_arrays([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 5]])
        self.assertEqual((bad_mesh.exception.status, bad_mesh.exception.code), (422, "invalid-mesh"))
        self.assertIn("face 0", bad_mesh.exception.detail)
        with self.assertRaises(FlatcutError) as bad_parameter:
            self.client.submit_file(COW, strategy="sideways")
        self.assertEqual(bad_parameter.exception.code, "invalid-parameter")
        self.assertEqual(bad_parameter.exception.problem["parameter"], "strategy")
        with self.assertRaises(FlatcutError) as unknown:
            self.client.status("no-such-job")
        self.assertEqual((unknown.exception.status, unknown.exception.code), (404, "job-not-found"))
        with self.assertRaises(FlatcutError) as unreachable:
            Client("http://127.0.0.1:9", timeout=2).status("x")
        self.assertEqual(unreachable.exception.status, 0)

    def test_cancel_a_queued_job_and_list_it(self):
        vertices, faces = curved_patch()
        with held_jobs():
            running = self.client.submit_arrays(vertices, faces)
            queued = self.client.submit_arrays(vertices, faces, units="cm")  # one worker: it waits behind the first
            wait_until_held(self.client, running["id"])
            cancelled = self.client.cancel(queued["id"])
            self.assertEqual(cancelled["state"], "cancelled")
            with self.assertRaises(JobFailed) as failed:
                self.client.wait(queued["id"], timeout=10)
            self.assertEqual(failed.exception.job["state"], "cancelled")
            listed = [job["id"] for job in self.client.jobs(state="cancelled")]
            self.assertIn(queued["id"], listed)
            with self.assertRaises(WaitTimeout):
                self.client.wait(running["id"], timeout=0.01)
        self.assertEqual(self.client.wait(running["id"], timeout=120)["state"], "succeeded")
        with self.assertRaises(FlatcutError) as gone:
            self.client.result(queued["id"])
        self.assertEqual(gone.exception.status, 409)

    def test_synchronous_flatten(self):
        vertices, faces = curved_patch(4)
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "patch.obj")
            with open(path, "w") as f:
                f.writelines(f"v {x} {y} {z}\n" for x, y, z in vertices)
                f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces)
            result = self.client.flatten_file(path)
            self.assertEqual(len(result["pattern"]["faces"]), len(faces))
            svg = self.client.flatten_file(path, format="svg")
            self.assertTrue(ElementTree.fromstring(svg).tag.endswith("svg"))

    def test_command_line_tool(self):
        with tempfile.TemporaryDirectory() as folder:
            svg, document = os.path.join(folder, "cow.svg"), os.path.join(folder, "cow.json")
            tool = [sys.executable, os.path.join(HERE, "flatcut_client.py"), "--url", URL]
            run = subprocess.run(tool + ["submit", COW, "--param", "units=cm", "--svg", svg, "-o", document],
                                 capture_output=True, text=True, timeout=180)
            self.assertEqual(run.returncode, 0, run.stderr)
            job = json.loads(run.stdout.splitlines()[0])
            with open(document) as f:
                result = json.load(f)
            self.assertEqual(len(result["pattern"]["faces"]), COW_FACES)
            self.assertEqual(result["pattern"]["units"], "cm")
            self.assertTrue(ElementTree.parse(svg).getroot().tag.endswith("svg"))
            status = subprocess.run(tool + ["status", job["id"]], capture_output=True, text=True, timeout=30)
            self.assertEqual(json.loads(status.stdout)["state"], "succeeded")
            refused = subprocess.run(tool + ["submit", COW, "--param", "strategy=sideways"], capture_output=True, text=True, timeout=30)
            self.assertEqual(refused.returncode, 1)
            self.assertIn("invalid-parameter", refused.stderr)


def counting_posts(client):
    """Records the Idempotency-Key of every POST the client sends."""
    keys, send = [], client._request

    def request(method, path, **kwargs):
        if method == "POST":
            keys.append(kwargs["headers"]["Idempotency-Key"])
        return send(method, path, **kwargs)

    client._request = request
    return keys


@unittest.skipUnless(DAEMON, "FLATCUT_DAEMON is not set (run through tests/clients/with_server.py)")
class RetryTest(unittest.TestCase):
    """The client's retries of a refused submission, against a daemon of its own with a queue of one."""

    def setUp(self):
        self.folder = tempfile.mkdtemp(prefix="flatcut-retry-")
        self.hold_file = os.path.join(self.folder, "hold-jobs")
        with open(self.hold_file, "w") as f:
            f.write("held\n")
        self.daemon, url = start_daemon(DAEMON, ["--workers", "1", "--queue-max", "1", "--test-hold-file", self.hold_file],
                                        self.folder)
        self.client = Client(url, timeout=30, retries=2)

    def tearDown(self):
        self.daemon.kill()
        self.daemon.wait()
        subprocess.run(["rm", "-rf", self.folder], check=True)

    def test_a_submission_refused_for_a_full_queue_is_retried_with_the_same_key(self):
        vertices, faces = curved_patch()
        running = self.client.submit_arrays(vertices, faces)
        wait_until_held(self.client, running["id"])
        queued = self.client.submit_arrays(vertices, faces, units="cm")  # the queue of one is full
        posts = counting_posts(self.client)
        # The queue frees a second later, before the retry that Retry-After (5 s) puts off.
        freeing = threading.Timer(1.0, self.client.cancel, [queued["id"]])
        freeing.start()
        accepted = self.client.submit_arrays(vertices, faces, units="in")
        freeing.join()
        self.assertEqual(len(posts), 2)  # refused with 429, then accepted
        self.assertEqual(posts[0], posts[1])
        self.assertEqual(accepted["state"], "queued")
        os.remove(self.hold_file)
        self.assertEqual(self.client.wait(accepted["id"], timeout=60)["state"], "succeeded")
        self.assertEqual(self.client.result(accepted["id"])["pattern"]["units"], "in")

    def test_a_submission_refused_while_the_service_restarts_is_retried(self):
        os.remove(self.hold_file)
        send, refused = self.client._request, []

        def shutting_down_once(method, path, **kwargs):
            if not refused:  # what a draining flatcutd answers: 503 with Retry-After (5 s; 1 here)
                refused.append(method)
                raise FlatcutError(503, "shutting-down", "the service is shutting down", {"retry_after": 1})
            return send(method, path, **kwargs)

        self.client._request = shutting_down_once
        posts = counting_posts(self.client)
        vertices, faces = curved_patch()
        accepted = self.client.submit_arrays(vertices, faces)
        self.assertEqual(len(posts), 2)
        self.assertEqual(posts[0], posts[1])
        self.assertEqual(self.client.wait(accepted["id"], timeout=60)["state"], "succeeded")

    def test_retries_end_with_the_last_refusal(self):
        vertices, faces = curved_patch()
        running = self.client.submit_arrays(vertices, faces)
        wait_until_held(self.client, running["id"])
        self.client.submit_arrays(vertices, faces, units="cm")
        self.client.retries = 0
        with self.assertRaises(FlatcutError) as refused:
            self.client.submit_arrays(vertices, faces, units="in")
        self.assertEqual(refused.exception.status, 429)
        self.assertEqual(refused.exception.code, "queue-full")
        self.assertEqual(refused.exception.problem["retry_after"], 5)


if __name__ == "__main__":
    unittest.main()
