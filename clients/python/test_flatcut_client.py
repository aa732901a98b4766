"""Tests of the Python client against a real flatcutd at FLATCUT_URL (tests/clients/with_server.py starts
one; ctest runs it with --workers 1, so that a second job waits in the queue). Each test checks what
the service made, not only that it answered."""

import json
import os
import subprocess
import sys
import tempfile
import unittest
import uuid
import xml.etree.ElementTree as ElementTree

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "clients"))
from curved_patch import curved_patch  # noqa: E402
from flatcut_client import Client, FlatcutError, JobFailed, WaitTimeout  # noqa: E402

COW = os.path.join(HERE, "..", "..", "tests", "data", "cow.obj")
COW_FACES = 5804
URL = os.environ.get("FLATCUT_URL")


@unittest.skipUnless(URL, "FLATCUT_URL is not set (run through tests/clients/with_server.py)")
class ClientTest(unittest.TestCase):
    def setUp(self):
        self.client = Client(URL, timeout=30)

    def test_a_mesh_file_goes_through_and_every_format_reads_back(self):
        stages = []
        job = self.client.submit_file(COW, strategy="auto", units="mm")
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
        self.assertTrue(dxf.startswith("0\nSECTION"))
        self.assertIn("POLYLINE", dxf)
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
        running = self.client.submit_file(COW)
        queued = self.client.submit_file(COW)  # one worker: it waits behind the first
        cancelled = self.client.cancel(queued["id"])
        self.assertEqual(cancelled["state"], "cancelled")
        with self.assertRaises(JobFailed) as failed:
            self.client.wait(queued["id"], timeout=10)
        self.assertEqual(failed.exception.job["state"], "cancelled")
        listed = [job["id"] for job in self.client.jobs(state="cancelled")]
        self.assertIn(queued["id"], listed)
        with self.assertRaises(WaitTimeout):
            self.client.wait(running["id"], timeout=0.01)
        self.client.wait(running["id"], timeout=120)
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


if __name__ == "__main__":
    unittest.main()
