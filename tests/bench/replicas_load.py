#!/usr/bin/env python3
"""Load figures of flatcutd's two job stores on this machine: a real redis-server (AOF on) and real
flatcutd replicas on loopback, a small mesh (the 6 x 6 curved patch, 72 triangles).

For each configuration:
  - throughput: JOBS jobs submitted at once by 8 threads, round-robin over the replicas, then polled until
    every one is final; jobs per second from the first submission to the last job's finished_at; then
    the same for 40 cow jobs (5,804 triangles), where the job's own work dominates;
  - status p99: wrk GETs one job's status through the first replica for 4 s while every worker of every
    replica runs cow jobs.
Usage: tests/bench/replicas_load.py [JOBS]   (after a Release build in build/)
"""
import datetime
import http.client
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

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
DAEMON = os.path.join(ROOT, "build", "bin", "flatcutd")
JOBS = int(sys.argv[1]) if len(sys.argv) > 1 else 600


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def request(port, method, path, body=None, content_type="application/json"):
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    connection.request(method, path, body, {"Content-Type": content_type} if body is not None else {})
    response = connection.getresponse()
    data = response.read()
    connection.close()
    return response.status, data


def start_daemon(folder, name, flags):
    log = open(os.path.join(folder, name + ".log"), "w")
    process = subprocess.Popen([DAEMON, "--port", "0", "--data-dir", os.path.join(folder, name)] + flags, stderr=log)
    for _ in range(500):
        with open(log.name) as f:
            found = re.search(r'"event":"listening".*?"port":(\d+)', f.read())
        if found:
            return process, int(found.group(1))
        time.sleep(0.02)
    raise RuntimeError("flatcutd did not start: " + open(log.name).read())


def finished_at(port, job):
    status = json.loads(request(port, "GET", "/v1/jobs/" + job)[1])
    if status["state"] in ("queued", "running"):
        return None
    assert status["state"] == "succeeded", status
    return datetime.datetime.strptime(status["finished_at"], "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=datetime.timezone.utc).timestamp()


def throughput(ports, body, content_type, jobs):
    ids, lock = [], threading.Lock()

    def submitter(t):
        connection = http.client.HTTPConnection("127.0.0.1", ports[t % len(ports)], timeout=30)
        for _ in range(t, jobs, 8):
            connection.request("POST", "/v1/jobs", body, {"Content-Type": content_type})
            response = connection.getresponse()
            reply = json.loads(response.read())
            assert response.status == 202, reply
            with lock:
                ids.append(reply["id"])

    start = time.time()
    threads = [threading.Thread(target=submitter, args=(t,)) for t in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    submitted = time.time()
    last = 0.0
    for job in ids:
        while True:
            done = finished_at(ports[0], job)
            if done is not None:
                last = max(last, done)
                break
            time.sleep(0.05)
    return len(ids) / (last - start), submitted - start


def status_p99(ports, workers, cow):
    for port in ports:
        for _ in range(4 * workers):
            request(port, "POST", "/v1/jobs", cow, "model/obj")
    job = json.loads(request(ports[0], "POST", "/v1/jobs", cow, "model/obj")[1])["id"]
    time.sleep(0.3)
    out = subprocess.run(["wrk", "-t1", "-c2", "-d4s", "--latency", f"http://127.0.0.1:{ports[0]}/v1/jobs/{job}"],
                         capture_output=True, text=True, check=True).stdout
    p50 = re.search(r"^\s+50%\s+(\S+)", out, re.M).group(1)
    p99 = re.search(r"^\s+99%\s+(\S+)", out, re.M).group(1)
    return p50, p99


def run(label, replicas, workers, appendfsync, body, cow):
    folder = tempfile.mkdtemp(prefix="flatcut-replicas-")
    processes = []
    try:
        flags = ["--workers", str(workers), "--queue-max", "1000000", "--result-ttl-s", "600"]
        if appendfsync:
            redis_port = free_port()
            processes.append(subprocess.Popen(
                ["redis-server", "--port", str(redis_port), "--bind", "127.0.0.1", "--dir", folder, "--appendonly", "yes",
                 "--appendfsync", appendfsync, "--save", "", "--logfile", os.path.join(folder, "redis.log")]))
            while subprocess.run(["redis-cli", "-p", str(redis_port), "ping"], capture_output=True, text=True).stdout.strip() != "PONG":
                time.sleep(0.05)
            flags += ["--store", f"redis://127.0.0.1:{redis_port}/0"]
        ports = []
        for r in range(replicas):
            process, port = start_daemon(folder, f"r{r}", flags)
            processes.append(process)
            ports.append(port)
        rate, submit_s = throughput(ports, body, "application/json", JOBS)
        cow_rate, _ = throughput(ports, cow, "model/obj", 40)
        p50, p99 = status_p99(ports, workers, cow)
        print(f"| {label} | {replicas} | {workers} | {rate:.0f} | {submit_s:.2f} s | {cow_rate:.1f} | {p50} | {p99} |", flush=True)
    finally:
        for process in processes:
            process.kill()
            process.wait()
        shutil.rmtree(folder, ignore_errors=True)


def main():
    body_file = tempfile.mktemp(suffix=".json")
    subprocess.run([sys.executable, os.path.join(ROOT, "tests", "clients", "curved_patch.py"), "6", body_file], check=True)
    body = open(body_file, "rb").read()
    os.remove(body_file)
    cow = open(os.path.join(ROOT, "tests", "data", "cow.obj"), "rb").read()
    print(f"{JOBS} jobs of the 6 x 6 patch, 40 of the cow; status p50/p99 with every worker running cow jobs")
    print("| store | replicas | workers each | patch jobs/s | submitting them took | cow jobs/s | status p50 | status p99 |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    run("data folder", 1, 2, None, body, cow)
    run("Redis, appendfsync always", 1, 2, "always", body, cow)
    run("Redis, appendfsync always", 3, 1, "always", body, cow)
    run("Redis, appendfsync everysec", 3, 1, "everysec", body, cow)
    run("Redis, appendfsync always", 3, 2, "always", body, cow)


if __name__ == "__main__":
    main()
