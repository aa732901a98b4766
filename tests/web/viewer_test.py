#!/usr/bin/env python3
"""The web viewer (server/web, served by flatcutd at /) in a real headless Chromium, driven by
chromedriver through Selenium, against real flatcutd daemons on loopback that the test starts and
stops itself: the cow uploaded through the file input, its 3D view and 2D pattern checked against the
result the service gives, every download link fetched and read, a bad file's error shown in the
service's words, a large mesh cancelled, a job opened by its URL, and a second service with API keys
called from the first one's page across origins.

Usage: viewer_test.py FLATCUTD CHROMIUM CHROMEDRIVER DATA_DIR [unittest args]
FLATCUT_SCREENSHOTS=FOLDER also saves the page's screenshots there (docs/images takes them).
"""
import io
import json
import os
import shutil
import subprocess
import sys
import time
import tempfile
import unittest
import urllib.request
import xml.etree.ElementTree as ElementTree

import ezdxf
from PIL import Image
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common import utils
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select, WebDriverWait

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "clients"))
from with_server import start_daemon  # noqa: E402

FLATCUTD, CHROMIUM, CHROMEDRIVER, DATA = (os.path.abspath(a) for a in sys.argv[1:5])
del sys.argv[1:5]

# The seam colours of server/web/result_model.js, by reason.
REASON_COLOURS = {"strain": (0xD6, 0x27, 0x28), "curvature": (0xFF, 0x7F, 0x0E), "closed_seed": (0x94, 0x67, 0xBD),
                  "loop_join": (0x17, 0xBE, 0xCF), "handle": (0x8C, 0x56, 0x4B), "flip": (0xE3, 0x77, 0xC2),
                  "overlap": (0xBC, 0xBD, 0x22), "user": (0x1F, 0x77, 0xB4), "file": (0x2C, 0xA0, 0x2C)}


class LoopbackService(Service):
    """chromedriver reached at 127.0.0.1: Selenium's own service asks for "localhost", which a machine
    without /etc/hosts (a bare chroot) cannot resolve."""

    @property
    def service_url(self):
        return f"http://127.0.0.1:{self.port}"

    def is_connectable(self):
        return utils.is_connectable(self.port, "127.0.0.1")


def start_browser(profile, downloads):
    """Chromium started here, with its DevTools on a loopback port, and chromedriver attached to it by
    address (chromedriver starting Chromium itself reaches it at "localhost" too). Returns (driver,
    Chromium's process)."""
    port = utils.free_port()
    # As this machine's network is closed: no background connections, no first-run, no sync. WebGL on
    # SwiftShader, the software renderer, since there is no GPU.
    chromium = subprocess.Popen(
        [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1400,1000", f"--user-data-dir={profile}", f"--remote-debugging-port={port}", "about:blank"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 30
    while not utils.is_connectable(port, "127.0.0.1"):
        if time.monotonic() > deadline or chromium.poll() is not None:
            chromium.kill()
            raise SystemExit(f"Chromium did not open its DevTools port within 30 s (exit status {chromium.poll()})")
        time.sleep(0.1)
    options = webdriver.ChromeOptions()
    options.debugger_address = f"127.0.0.1:{port}"
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=LoopbackService(CHROMEDRIVER))
    driver.execute_cdp_cmd("Browser.setDownloadBehavior", {"behavior": "allow", "downloadPath": downloads})
    return driver, chromium


def fetch(url, headers=None, data=None, method=None):
    request = urllib.request.Request(url, data=data, headers=headers or {}, method=method)
    try:
        with urllib.request.urlopen(request, timeout=60) as answer:
            return answer.status, answer.headers, answer.read()
    except urllib.error.HTTPError as error:
        return error.code, error.headers, error.read()


def write_sphere(path, rings, segments):
    """A closed UV sphere of 2 * rings * segments faces, written as OBJ."""
    import math
    with open(path, "w") as out:
        out.write("v 0 0 1\n")
        for i in range(1, rings):
            theta = math.pi * i / rings
            for j in range(segments):
                phi = 2 * math.pi * j / segments
                out.write(f"v {math.sin(theta) * math.cos(phi):.7f} {math.sin(theta) * math.sin(phi):.7f} {math.cos(theta):.7f}\n")
        out.write("v 0 0 -1\n")
        bottom = 2 + (rings - 1) * segments
        ring = lambda i, j: 2 + (i - 1) * segments + j % segments  # noqa: E731 (1-based OBJ ids)
        for j in range(segments):
            out.write(f"f 1 {ring(1, j)} {ring(1, j + 1)}\n")
            out.write(f"f {bottom} {ring(rings - 1, j + 1)} {ring(rings - 1, j)}\n")
        for i in range(1, rings - 1):
            for j in range(segments):
                out.write(f"f {ring(i, j)} {ring(i + 1, j)} {ring(i + 1, j + 1)}\nf {ring(i, j)} {ring(i + 1, j + 1)} {ring(i, j + 1)}\n")


class ViewerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="flatcut-viewer-")
        cls.daemons = []
        cls.process, cls.url = cls.start_daemon("main", ["--workers", "1"])
        cls.downloads = os.path.join(cls.folder, "downloads")
        os.makedirs(cls.downloads)
        cls.browser, cls.chromium = start_browser(os.path.join(cls.folder, "profile"), cls.downloads)

    @classmethod
    def tearDownClass(cls):
        cls.browser.quit()
        cls.chromium.terminate()
        cls.chromium.wait(timeout=30)
        for process in cls.daemons:
            process.terminate()
            process.wait(timeout=30)
        shutil.rmtree(cls.folder, ignore_errors=True)

    def tearDown(self):
        # No script error on the page (a failed request is the network's entry, and some are meant).
        errors = [entry for entry in self.browser.get_log("browser") if entry["level"] == "SEVERE" and entry["source"] == "javascript"]
        self.assertEqual(errors, [])

    @classmethod
    def start_daemon(cls, name, flags):
        data_dir = os.path.join(cls.folder, name)
        os.makedirs(data_dir)
        process, url = start_daemon(FLATCUTD, flags, data_dir)
        cls.daemons.append(process)
        return process, url

    def element(self, id):
        return self.browser.find_element(By.ID, id)

    def submit(self, path, page=None):
        """Loads the page, chooses the file and presses Flatten."""
        self.browser.get(page or self.url + "/")
        self.element("mesh-file").send_keys(path)
        self.element("submit").click()

    def wait_for_result(self, timeout=120):
        """Waits until the progress bar is full and the result is drawn; returns the job id."""
        WebDriverWait(self.browser, timeout).until(
            lambda b: self.element("error").is_displayed() or (
                self.element("result").is_displayed() and b.execute_script("return document.getElementById('progress').value") == 1))
        self.assertFalse(self.element("error").is_displayed(), self.element("error").text)
        self.assertEqual(self.element("stage").text, "succeeded")
        return self.element("job-id").text

    def screenshot(self, name):
        folder = os.environ.get("FLATCUT_SCREENSHOTS")
        if folder:
            self.browser.save_screenshot(os.path.join(folder, name))

    def test_cow_is_shown_in_3d_and_2d_and_every_format_downloads(self):
        self.submit(os.path.join(DATA, "cow.obj"))
        job = self.wait_for_result()
        status, _, body = fetch(f"{self.url}/v1/jobs/{job}/result")
        self.assertEqual(status, 200)
        result = json.loads(body)

        # The 3D view: drawn (not the blank background), and each seam reason's colour on it.
        canvas = self.element("model-view")
        picture = Image.open(io.BytesIO(canvas.screenshot_as_png)).convert("RGB")
        pixels = list(picture.getdata())
        background = pixels[0]
        drawn = sum(1 for p in pixels if max(abs(a - b) for a, b in zip(p, background)) > 30)
        self.assertGreater(drawn / len(pixels), 0.05, "the 3D view is blank")
        # A seam of one reason may be out of sight from the first viewpoint (the cow's one closed-seed cut
        # is); the reason with the most seams is not.
        paths_by_reason = {}
        for path in result["seams"]["paths"]:
            paths_by_reason[path["reason"]] = paths_by_reason.get(path["reason"], 0) + 1
        reasons = set(paths_by_reason)
        most = max(paths_by_reason, key=paths_by_reason.get)
        near = sum(1 for p in pixels if max(abs(a - b) for a, b in zip(p, REASON_COLOURS[most])) < 24)
        self.assertGreater(near, 50, f"the {most} seams are not drawn in their colour {REASON_COLOURS[most]}")
        legend = self.element("legend").text
        for reason in reasons:
            self.assertIn(reason.replace("_", " "), legend)

        # The 2D view: one outline per piece of the result.
        pieces = self.browser.find_elements(By.CSS_SELECTOR, "#pattern-view path.piece")
        self.assertEqual(len(pieces), len(result["pattern"]["pieces"]))
        self.assertIn(f"{len(result['pattern']['pieces'])} pieces", self.element("summary").text)

        # Hovering a piece in 2D lights it up in both views and gives its figures.
        ActionChains(self.browser).move_to_element(pieces[0]).perform()
        WebDriverWait(self.browser, 5).until(lambda b: "P1" in self.element("piece-info").text)
        self.assertIn("highlighted", pieces[0].get_attribute("class"))
        area = result["flattening"]["pieces"][0]["area"]
        self.assertIn(f"{area:.2f}", self.element("piece-info").text)
        self.assertIn("Seam", self.element("piece-info").text)
        self.screenshot("viewer-cow.png")
        # ... and in 3D: the middle of the view is on the cow, whose piece is named and lit up in 2D too.
        ActionChains(self.browser).move_to_element(self.element("pattern-view")).move_by_offset(0, -300).perform()
        ActionChains(self.browser).move_to_element(canvas).perform()
        WebDriverWait(self.browser, 5).until(lambda b: "Piece" in self.element("piece-info").text)
        named = self.element("piece-info").text.split("Piece")[1].split()[0]
        lit = [path for path in pieces if "highlighted" in path.get_attribute("class")]
        self.assertEqual(len(lit), 1)
        self.assertEqual(f"P{int(lit[0].get_attribute('data-piece')) + 1}", named)

        # The 2D view zooms with the keyboard.
        before = self.element("pattern-view").get_dom_attribute("viewBox")
        self.element("pattern-view").send_keys("+")
        self.assertNotEqual(self.element("pattern-view").get_dom_attribute("viewBox"), before)

        # Every download link fetches a file its reader reads.
        links = {link.get_attribute("data-format"): link.get_attribute("href")
                 for link in self.browser.find_elements(By.CSS_SELECTOR, "#downloads a")}
        self.assertEqual(set(links), {"json", "protobuf", "svg", "pdf", "dxf", "dxf-aama", "obj"})
        for format, href in links.items():
            status, headers, body = fetch(href)
            self.assertEqual(status, 200, f"{format}: {body[:300]}")
            if format == "json":
                self.assertEqual(len(json.loads(body)["pattern"]["faces"]), 5804)
            elif format == "svg":
                self.assertTrue(ElementTree.fromstring(body).tag.endswith("svg"))
            elif format in ("dxf", "dxf-aama"):
                drawing = ezdxf.read(io.StringIO(body.decode()))
                self.assertTrue(list(drawing.modelspace()), f"{format}: nothing in the model space")
            elif format == "pdf":
                self.assertTrue(body.startswith(b"%PDF"))
                info = subprocess.run(["pdfinfo", "-"], input=body, capture_output=True, check=True).stdout.decode()
                self.assertIn("Pages:", info)
            elif format == "obj":
                self.assertEqual(body.count(b"\nf "), 5804)
            elif format == "protobuf":
                self.assertEqual(headers["Content-Type"], "application/x-protobuf")
                self.assertGreater(len(body), 10000)

        # The job's own URL opens it again, as a new visitor would.
        self.browser.get(f"{self.url}/?job={job}")
        self.assertEqual(self.wait_for_result(), job)
        self.assertEqual(len(self.browser.find_elements(By.CSS_SELECTOR, "#pattern-view path.piece")), len(result["pattern"]["pieces"]))
        # Coloured by strain, the model is drawn again.
        self.element("colour-by-strain").click()
        self.assertTrue(self.element("colour-by-strain").is_selected())

    def test_a_bad_file_shows_the_services_error(self):
        bad = os.path.join(self.folder, "bad.obj")
        with open(bad, "w") as out:
            out.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
        self.submit(bad)
        WebDriverWait(self.browser, 30).until(lambda b: self.element("error").is_displayed())
        with open(bad, "rb") as source:
            status, _, body = fetch(self.url + "/v1/jobs", {"Content-Type": "model/obj"}, source.read())
        problem = json.loads(body)
        self.assertEqual(status, 422)
        self.assertEqual(self.element("error-title").text, problem["title"])
        self.assertEqual(self.element("error-detail").text, problem["detail"])
        self.assertIn("line 4", self.element("error-detail").text)
        self.assertEqual(self.element("error").get_attribute("role"), "alert")
        self.screenshot("viewer-error.png")

    def test_a_large_mesh_is_cancelled(self):
        large = os.path.join(self.folder, "sphere.obj")
        write_sphere(large, 400, 500)  # 399,000 faces: tens of seconds of work
        self.submit(large)
        WebDriverWait(self.browser, 60).until(lambda b: self.element("stage").text.startswith("running"))
        job = self.element("job-id").text
        self.element("cancel").click()
        WebDriverWait(self.browser, 60).until(lambda b: self.element("stage").text == "cancelled")
        status, _, body = fetch(f"{self.url}/v1/jobs/{job}")
        self.assertEqual(json.loads(body)["state"], "cancelled")
        self.assertFalse(self.element("result").is_displayed())
        self.assertFalse(self.element("error").is_displayed())

    def test_the_files_own_panels(self):
        # The t-shirt's texture charts as its seams, nothing cut besides: its 4 panels, drawn as file seams.
        self.browser.get(self.url + "/")
        self.element("mesh-file").send_keys(os.path.join(DATA, "tshirt.obj"))
        Select(self.element("seams-from")).select_by_value("uv")
        self.element("auto-cuts").click()
        self.element("units").send_keys("cm")
        self.element("submit").click()
        job = self.wait_for_result()
        _, _, body = fetch(f"{self.url}/v1/jobs/{job}/result")
        result = json.loads(body)
        self.assertEqual(result["params"]["seams_from"], "uv")
        self.assertFalse(result["params"]["auto_cuts"])
        self.assertEqual({path["reason"] for path in result["seams"]["paths"]}, {"file"})
        self.assertEqual(len(self.browser.find_elements(By.CSS_SELECTOR, "#pattern-view path.piece")), 4)
        self.assertIn("file", self.element("legend").text)

    def test_another_origin_with_an_api_key(self):
        # A second service with keys, allowing the first one's origin: the first one's page calls it.
        _, keyed = self.start_daemon("keyed", ["--workers", "1", "--api-keys", "secret-key", "--cors-origins", self.url])
        self.browser.get(f"{self.url}/?service={keyed}")
        self.element("mesh-file").send_keys(os.path.join(DATA, "hemisphere.off"))
        self.browser.find_element(By.CSS_SELECTOR, "#job-form details summary").click()
        self.element("api-key").send_keys("wrong-key")
        self.element("submit").click()
        WebDriverWait(self.browser, 30).until(lambda b: self.element("error").is_displayed())
        self.assertIn("API key", self.element("error-detail").text)

        key = self.element("api-key")
        key.clear()
        key.send_keys("secret-key")
        self.element("submit").click()
        job = self.wait_for_result()
        status, _, _ = fetch(f"{keyed}/v1/jobs/{job}", {"Authorization": "Bearer secret-key"})
        self.assertEqual(status, 200)  # the job is the keyed service's
        # A download from another origin with a key is fetched by the page and saved.
        self.browser.find_element(By.CSS_SELECTOR, "#downloads a[data-format='svg']").click()
        saved = os.path.join(self.downloads, f"{job}.svg")
        WebDriverWait(self.browser, 30).until(lambda b: os.path.exists(saved))
        with open(saved, "rb") as svg:
            self.assertTrue(ElementTree.fromstring(svg.read()).tag.endswith("svg"))
        # The key is kept for the tab, not beyond it.
        self.browser.refresh()
        self.assertEqual(self.element("api-key").get_attribute("value"), "secret-key")


if __name__ == "__main__":
    unittest.main(verbosity=2)
