#!/usr/bin/env python3
"""Client of the flatcut service (flatcutd), standard library only (Python 3.9+).

As a library::

    from flatcut_client import Client
    client = Client("http://localhost:8080")
    job = client.submit_file("cow.obj", strategy="auto")
    client.wait(job["id"], timeout=120)
    pattern = client.result(job["id"])                    # the result document, as a dict
    svg = client.result(job["id"], format="svg")          # bytes

As a tool::

    python3 flatcut_client.py submit cow.obj --wait --svg cow.svg -o cow.json

Every submission carries an ``Idempotency-Key`` (a new UUID unless one is given), so the client may
retry it after a dropped connection, a ``429`` or a ``503`` without creating a second job. Errors of
the service are raised as :class:`FlatcutError`, carrying its ``code`` and ``detail``.
"""

import argparse
import json
import os
import sys
import time
import urllib.error
import urllib.parse
import urllib.request
import uuid

__all__ = ["Client", "FlatcutError", "JobFailed", "WaitTimeout", "FORMATS", "MEDIA_TYPES"]

# Result formats and the media types the service answers them with.
FORMATS = {
    "json": "application/json",
    "protobuf": "application/x-protobuf",
    "svg": "image/svg+xml",
    "obj": "model/obj",
    "dxf": "image/vnd.dxf",
}
# Mesh files the service reads, by file extension.
MEDIA_TYPES = {".obj": "model/obj", ".off": "model/off", ".ply": "model/ply", ".stl": "model/stl"}
FINAL_STATES = ("succeeded", "failed", "cancelled")


class FlatcutError(Exception):
    """An error answered by the service (``application/problem+json``), or a failure to reach it.

    ``status`` is the HTTP status (0 when the service could not be reached), ``code`` the service's
    stable code (``invalid-mesh``, ``queue-full``, ...), ``detail`` its explanation, and ``problem``
    the whole problem document.
    """

    def __init__(self, status, code, detail, problem=None):
        super().__init__(f"{status} {code}: {detail}" if status else f"{code}: {detail}")
        self.status = status
        self.code = code
        self.detail = detail
        self.problem = problem or {}


class JobFailed(FlatcutError):
    """A job that ended ``failed`` or ``cancelled``; ``job`` is its last status."""

    def __init__(self, job):
        error = job.get("error") or {}
        super().__init__(0, error.get("code", job["state"]), error.get("detail", f"job {job['id']} {job['state']}"), error)
        self.job = job


class WaitTimeout(FlatcutError):
    """The job was not final within the time given to :meth:`Client.wait`; ``job`` is its last status."""

    def __init__(self, job, timeout):
        super().__init__(0, "wait-timeout", f"job {job['id']} still {job['state']} after {timeout} s", None)
        self.job = job


class Client:
    """A flatcut service at ``base_url`` (``http://host:port``; a path prefix behind a proxy is kept).

    ``api_key`` is sent as ``Authorization: Bearer``; ``timeout`` bounds each HTTP request in seconds;
    ``retries`` is how many times a submission is retried after a dropped connection, 429 or 503.
    """

    def __init__(self, base_url="http://localhost:8080", api_key=None, timeout=60.0, retries=3):
        self.base_url = base_url.rstrip("/")
        self.api_key = api_key
        self.timeout = timeout
        self.retries = retries

    # -- submitting -----------------------------------------------------------------------------

    def submit_file(self, path, format=None, idempotency_key=None, **params):
        """Submits the mesh file at ``path`` (OBJ, OFF, PLY or STL; ``format`` if the extension does
        not say). Parameters (``strategy``, ``units``, ...) go in the query. Returns the job's status."""
        with open(path, "rb") as f:
            data = f.read()
        return self.submit_bytes(data, format or _format_of(path), idempotency_key=idempotency_key, **params)

    def submit_bytes(self, data, format, idempotency_key=None, **params):
        """Submits a mesh file's bytes in ``format`` ("obj", "off", "ply" or "stl")."""
        headers = {"Content-Type": MEDIA_TYPES["." + format]}
        return self._submit("/v1/jobs", data, headers, params, idempotency_key)

    def submit_arrays(self, vertices, faces, idempotency_key=None, **params):
        """Submits a mesh as arrays: ``vertices`` [[x, y, z], ...] and ``faces`` [[i, j, k], ...]
        (0-based); parameters go in the JSON body."""
        body = json.dumps({"mesh": {"vertices": vertices, "faces": faces}, "params": params}).encode()
        return self._submit("/v1/jobs", body, {"Content-Type": "application/json"}, {}, idempotency_key)

    def flatten_file(self, path, format="json", mesh_format=None, **params):
        """The synchronous form (``POST /v1/flatten``) for small meshes: the result itself, as
        :meth:`result` returns it."""
        with open(path, "rb") as f:
            data = f.read()
        headers = {"Content-Type": MEDIA_TYPES["." + (mesh_format or _format_of(path))], "Accept": FORMATS[format]}
        _, _, body = self._request("POST", "/v1/flatten", body=data, headers=headers, query=params)
        return json.loads(body) if format == "json" else body

    # -- following a job ------------------------------------------------------------------------

    def status(self, job_id):
        """The job's status: ``id``, ``state``, ``progress``, ``stage``, times, ``error``."""
        return self._json("GET", f"/v1/jobs/{_quote(job_id)}")

    def wait(self, job_id, timeout=None, poll=0.25, on_progress=None):
        """Polls the job until it is final and returns its status. Raises :class:`JobFailed` if it
        failed or was cancelled and :class:`WaitTimeout` after ``timeout`` seconds (None: no limit).
        ``on_progress(status)`` is called on every poll."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            job = self.status(job_id)
            if on_progress:
                on_progress(job)
            if job["state"] in FINAL_STATES:
                if job["state"] != "succeeded":
                    raise JobFailed(job)
                return job
            if deadline is not None and time.monotonic() >= deadline:
                raise WaitTimeout(job, timeout)
            delay = poll if deadline is None else min(poll, max(0.0, deadline - time.monotonic()))
            time.sleep(delay)
            poll = min(poll * 1.5, 2.0)

    def result(self, job_id, format="json"):
        """The finished job's result: a dict for "json", bytes for "protobuf", "svg", "obj", "dxf",
        "dxf-aama" (the AAMA / ASTM D6673 layout), "pdf" (to print, on the job's paper), "marker-svg" and
        "marker-dxf" (the pieces nested on the job's nest_width)."""
        _, _, body = self._request("GET", f"/v1/jobs/{_quote(job_id)}/result", query={"format": format})
        return json.loads(body) if format == "json" else body

    def cancel(self, job_id):
        """Cancels the job: a queued one at once, a running one at its next stage. Returns its status."""
        return self._json("DELETE", f"/v1/jobs/{_quote(job_id)}")

    def list(self, state=None, limit=None, after=None):
        """A page of jobs, oldest first: ``{"jobs": [...], "next": after-of-next-page or null}``."""
        query = {k: v for k, v in (("state", state), ("limit", limit), ("after", after)) if v is not None}
        return self._json("GET", "/v1/jobs", query=query)

    def jobs(self, state=None):
        """Every job (with ``state``, if given), page after page."""
        after = None
        while True:
            page = self.list(state=state, after=after)
            yield from page["jobs"]
            after = page.get("next")
            if not after:
                return

    # -- HTTP -----------------------------------------------------------------------------------

    def _submit(self, path, body, headers, query, idempotency_key):
        headers = dict(headers, **{"Idempotency-Key": idempotency_key or str(uuid.uuid4())})
        for attempt in range(self.retries + 1):
            try:
                _, _, answer = self._request("POST", path, body=body, headers=headers, query=query)
                return json.loads(answer)
            except FlatcutError as error:
                # The same key makes a retry safe: at worst it returns the job the first try made.
                retriable = error.status in (0, 429, 503)
                if not retriable or attempt == self.retries:
                    raise
                time.sleep(min(float(error.problem.get("retry_after", 1 + attempt)), 10.0))

    def _json(self, method, path, query=None):
        _, _, body = self._request(method, path, query=query)
        return json.loads(body)

    def _request(self, method, path, body=None, headers=None, query=None):
        url = self.base_url + path
        if query:
            url += "?" + urllib.parse.urlencode({k: _query_value(v) for k, v in query.items()})
        headers = dict(headers or {})
        if self.api_key:
            headers["Authorization"] = "Bearer " + self.api_key
        request = urllib.request.Request(url, data=body, method=method, headers=headers)
        try:
            with urllib.request.urlopen(request, timeout=self.timeout) as response:
                return response.status, response.headers, response.read()
        except urllib.error.HTTPError as error:
            raise _problem(error) from None
        except (urllib.error.URLError, ConnectionError, TimeoutError) as error:
            reason = getattr(error, "reason", error)
            raise FlatcutError(0, "unreachable", f"{method} {url}: {reason}") from None


def _problem(error):
    body = error.read()
    try:
        problem = json.loads(body)
    except ValueError:
        problem = {"detail": body.decode("utf-8", "replace").strip() or error.reason}
    retry_after = error.headers.get("Retry-After")
    if retry_after and retry_after.isdigit():
        problem.setdefault("retry_after", int(retry_after))
    return FlatcutError(error.code, problem.get("code", f"http-{error.code}"), problem.get("detail", error.reason), problem)


def _format_of(path):
    extension = os.path.splitext(path)[1].lower()
    if extension not in MEDIA_TYPES:
        raise ValueError(f"{path}: cannot tell the mesh format from '{extension}'; give format= (obj, off, ply, stl)")
    return extension[1:]


def _quote(job_id):
    return urllib.parse.quote(job_id, safe="")


def _query_value(value):
    return str(value).lower() if isinstance(value, bool) else str(value)


# -- command line ---------------------------------------------------------------------------------


def _progress_printer(stream):
    def show(job):
        if stream.isatty():
            stream.write(f"\r{job['state']:<10} {job.get('stage', ''):<14} {100 * job.get('progress', 0):5.1f} %")
            if job["state"] in FINAL_STATES:
                stream.write("\n")
        stream.flush()

    return show


def _save_results(client, job_id, args):
    outputs = [("json", args.output), ("svg", args.svg), ("obj", args.obj), ("dxf", args.dxf), ("protobuf", args.pb)]
    for format, path in outputs:
        if path:
            data = client.result(job_id, format=format)
            with open(path, "wb") as f:
                f.write(json.dumps(data, indent=1).encode() if format == "json" else data)
            print(f"{format} -> {path}", file=sys.stderr)


def _parameters(pairs):
    params = {}
    for pair in pairs or []:
        name, sep, value = pair.partition("=")
        if not sep:
            raise SystemExit(f"--param takes NAME=VALUE, not '{pair}'")
        params[name] = value
    return params


def main(argv=None):
    parser = argparse.ArgumentParser(prog="flatcut_client.py", description="Submit meshes to a flatcut service and fetch their patterns.")
    parser.add_argument("--url", default=os.environ.get("FLATCUT_URL", "http://localhost:8080"), help="service address (FLATCUT_URL)")
    parser.add_argument("--api-key", default=os.environ.get("FLATCUT_API_KEY"), help="API key (FLATCUT_API_KEY)")
    commands = parser.add_subparsers(dest="command", required=True)

    def add_outputs(command):
        command.add_argument("-o", "--output", help="write the result document (JSON) here")
        command.add_argument("--svg", help="write the SVG pattern here")
        command.add_argument("--obj", help="write the OBJ (3D with texture coordinates) here")
        command.add_argument("--dxf", help="write the DXF outlines here")
        command.add_argument("--pb", help="write the protobuf result here")

    submit = commands.add_parser("submit", help="submit a mesh file")
    submit.add_argument("mesh")
    submit.add_argument("--format", choices=["obj", "off", "ply", "stl"], help="mesh format if the extension does not say")
    submit.add_argument("--param", action="append", metavar="NAME=VALUE", help="a parameter (strategy=auto, units=mm, ...)")
    submit.add_argument("--idempotency-key")
    submit.add_argument("--wait", action="store_true", help="wait for the job, showing its progress")
    submit.add_argument("--timeout", type=float, help="seconds to wait at most")
    add_outputs(submit)

    flatten = commands.add_parser("flatten", help="flatten a small mesh synchronously (POST /v1/flatten)")
    flatten.add_argument("mesh")
    flatten.add_argument("--param", action="append", metavar="NAME=VALUE")
    flatten.add_argument("-o", "--output", required=True)
    flatten.add_argument("--as", dest="result_format", choices=sorted(FORMATS), default="json")

    for name, text in (("status", "show a job's status"), ("cancel", "cancel a job")):
        commands.add_parser(name, help=text).add_argument("job")
    wait = commands.add_parser("wait", help="wait for a job and fetch its results")
    wait.add_argument("job")
    wait.add_argument("--timeout", type=float)
    add_outputs(wait)
    listing = commands.add_parser("list", help="list jobs")
    listing.add_argument("--state", choices=["queued", "running", "succeeded", "failed", "cancelled"])

    args = parser.parse_args(argv)
    client = Client(args.url, api_key=args.api_key)
    try:
        if args.command == "submit":
            job = client.submit_file(args.mesh, format=args.format, idempotency_key=args.idempotency_key, **_parameters(args.param))
            print(json.dumps(job))
            if args.wait or any((args.output, args.svg, args.obj, args.dxf, args.pb)):
                client.wait(job["id"], timeout=args.timeout, on_progress=_progress_printer(sys.stderr))
                _save_results(client, job["id"], args)
        elif args.command == "wait":
            print(json.dumps(client.wait(args.job, timeout=args.timeout, on_progress=_progress_printer(sys.stderr))))
            _save_results(client, args.job, args)
        elif args.command == "flatten":
            data = client.flatten_file(args.mesh, format=args.result_format, **_parameters(args.param))
            with open(args.output, "wb") as f:
                f.write(json.dumps(data).encode() if args.result_format == "json" else data)
        elif args.command == "status":
            print(json.dumps(client.status(args.job)))
        elif args.command == "cancel":
            print(json.dumps(client.cancel(args.job)))
        elif args.command == "list":
            for job in client.jobs(state=args.state):
                print(json.dumps(job))
    except FlatcutError as error:
        print(f"flatcut: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
