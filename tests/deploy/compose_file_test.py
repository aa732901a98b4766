#!/usr/bin/env python3
"""docker/: no Docker engine runs here, so the deployment files are checked against what they must agree
with. The compose file (parsed with Debian's python3-yaml): the service, its port, volume, health check,
restart policy, and every FLATCUT_* variable one that `flatcutd --help` documents; the proxy in front
with docker/nginx.conf; the replicas' compose file (three flatcutd on Redis with its AOF, the same
proxy) against the single one. The Dockerfile: its build stage runs only the install script and README's build
commands (which CI runs too), and its runtime stage installs every Debian package whose libraries
flatcutd links (ldd + dpkg -S), itself or as a dependency of one it names, runs as a non-root user,
and checks /healthz.

Usage: compose_file_test.py FLATCUTD
"""
import os
import re
import subprocess
import sys
import unittest

import yaml

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
DAEMON = sys.argv.pop(1)


def read(*path):
    with open(os.path.join(ROOT, *path)) as f:
        return f.read()


def documented_variables():
    text = subprocess.run([DAEMON, "--help"], capture_output=True, text=True, check=True).stdout
    return dict(re.findall(r"env (FLATCUT_[A-Z_]+), default '([^']*)'", text))


def dockerfile_stages():
    """[(base image, stage name, [(instruction, argument)])] of docker/Dockerfile."""
    stages = []
    text = re.sub(r"\\\n\s*", " ", read("docker", "Dockerfile"))
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        instruction, _, argument = line.partition(" ")
        if instruction == "FROM":
            image, _, name = argument.partition(" AS ")
            stages.append((image.strip(), name.strip(), []))
        else:
            stages[-1][2].append((instruction, argument.strip()))
    return stages


class ComposeFileTest(unittest.TestCase):
    def setUp(self):
        self.compose = yaml.safe_load(read("docker", "docker-compose.yml"))
        self.service = self.compose["services"]["flatcutd"]
        self.proxy = self.compose["services"]["proxy"]
        self.variables = documented_variables()

    def test_the_service_and_its_configuration(self):
        self.assertEqual(self.service["build"]["dockerfile"], "docker/Dockerfile")
        self.assertEqual(self.service["build"]["context"], "..")
        environment = self.service["environment"]
        self.assertGreater(len(environment), 5)
        for name in environment:
            self.assertIn(name, self.variables, f"{name} is not a variable flatcutd --help documents")
        self.assertEqual(self.service["restart"], "unless-stopped")
        # The drain gets its grace period before Docker's SIGKILL.
        grace = int(environment["FLATCUT_SHUTDOWN_GRACE_S"])
        self.assertGreater(int(self.service["stop_grace_period"].rstrip("s")), grace)

    def test_the_volume_holds_the_data_folder(self):
        data_dir = dockerfile_env()["FLATCUT_DATA_DIR"]
        mounts = dict(volume.split(":", 1) for volume in self.service["volumes"])
        self.assertEqual(mounts, {"flatcut-data": data_dir})
        self.assertIn("flatcut-data", self.compose["volumes"])
        self.assertIn(("VOLUME", data_dir), dockerfile_stages()[-1][2])

    def test_health_checks_probe_healthz_on_the_service_port(self):
        port = dockerfile_env()["FLATCUT_PORT"]
        self.assertEqual(self.service["expose"], [port])
        # Both probe the port the container is configured with, not a fixed 8080.
        self.assertEqual(self.service["healthcheck"]["test"][0], "CMD-SHELL")
        self.assertIn("http://127.0.0.1:$${FLATCUT_PORT}/healthz", self.service["healthcheck"]["test"][1])
        runtime = dict(dockerfile_stages()[-1][2])
        self.assertIn('"http://127.0.0.1:${FLATCUT_PORT}/healthz"', runtime["HEALTHCHECK"])
        self.assertNotIn(" CMD [", runtime["HEALTHCHECK"], "the exec form would not expand FLATCUT_PORT")
        self.assertEqual(self.proxy["depends_on"]["flatcutd"]["condition"], "service_healthy")

    def test_the_proxy_fronts_the_service_with_its_limits(self):
        conf = read("docker", "nginx.conf")
        self.assertIn("./nginx.conf:/etc/nginx/nginx.conf:ro", self.proxy["volumes"])
        published = [mapping.split(":") for mapping in self.proxy["ports"]]
        listen = re.search(r"listen (\d+);", conf).group(1)
        self.assertEqual([container for _, container in published], [listen])
        port = dockerfile_env()["FLATCUT_PORT"]
        self.assertIn(f"set $flatcutd flatcutd:{port};", conf)
        self.assertIn("proxy_pass http://$flatcutd;", conf)  # resolved at run time, as the resolver says
        self.assertRegex(conf, r"resolver 127\.0\.0\.11 valid=\d+s")
        body_mb = self.service["environment"]["FLATCUT_MAX_BODY_MB"]
        self.assertIn(f"client_max_body_size {body_mb}m;", conf)
        for directive in ("client_header_timeout", "client_body_timeout", "limit_conn ", "proxy_read_timeout", "proxy_send_timeout"):
            self.assertIn(directive, conf)
        self.assertNotIn("ports", self.service, "flatcutd is reached only through the proxy")

    def test_the_build_context_ignores_the_build_trees_without_buildkit(self):
        # The classic builder reads .dockerignore at the context's root only.
        self.assertEqual(self.service["build"]["context"], "..")
        ignored = read(".dockerignore").splitlines()
        for pattern in ("build", "build-*", ".git"):
            self.assertIn(pattern, ignored)
        self.assertFalse(os.path.exists(os.path.join(ROOT, "docker", "Dockerfile.dockerignore")))

    def test_the_build_stage_runs_what_ci_runs(self):
        (build_image, name, build), (runtime_image, _, runtime) = dockerfile_stages()
        self.assertEqual((build_image, name), ("debian:12", "build"))
        self.assertEqual(runtime_image, "debian:12-slim")
        runs = [argument for instruction, argument in build if instruction == "RUN"]
        readme = read("README.md")
        ci = read(".ci", "run")
        self.assertEqual(runs[0], "bash scripts/install-deps.sh")
        self.assertIn("bash scripts/install-deps.sh", ci)
        for command in runs[1].split(" && "):
            self.assertIn(command, readme, f"the image builds with '{command}', which README's first command does not run")
        self.assertEqual(len(runs), 2)

    def test_the_runtime_stage_has_every_library_flatcutd_links(self):
        runtime = dockerfile_stages()[-1][2]
        installs = " ".join(argument for instruction, argument in runtime if instruction == "RUN")
        packages = set(re.search(r"--no-install-recommends ([^&]+)", installs).group(1).split())
        ldd = subprocess.run(["ldd", DAEMON], capture_output=True, text=True, check=True).stdout
        needed = set()
        for path in re.findall(r"=> (\S+) \(", ldd):
            owner = subprocess.run(["dpkg", "-S", os.path.realpath(path)], capture_output=True, text=True)
            if owner.returncode != 0:
                owner = subprocess.run(["dpkg", "-S", path], capture_output=True, text=True)
            needed.add(owner.stdout.split(":")[0])
        needed -= {"libc6", "libgcc-s1", "libstdc++6"}  # in every Debian image
        needed -= depends_of(packages)  # apt installs what the listed packages depend on
        needed = {p for p in needed if not re.match(r"lib(asan|ubsan|lsan|tsan)\d", p)}  # when this is the sanitizer build
        self.assertTrue(needed)
        self.assertEqual(needed - packages, set(), "libraries flatcutd links that the runtime stage does not install")
        self.assertIn("curl", packages)  # the HEALTHCHECK
        user = [argument for instruction, argument in runtime if instruction == "USER"]
        self.assertEqual(len(user), 1)
        self.assertNotIn(user[0], ("root", "0"))
        self.assertEqual(dockerfile_env()["FLATCUT_ADDR"], "0.0.0.0")


class ReplicasComposeFileTest(unittest.TestCase):
    """docker/docker-compose.replicas.yml: three replicas on one Redis with its AOF, behind the same proxy."""

    def setUp(self):
        self.compose = yaml.safe_load(read("docker", "docker-compose.replicas.yml"))
        self.single = yaml.safe_load(read("docker", "docker-compose.yml"))
        self.service = self.compose["services"]["flatcutd"]
        self.redis = self.compose["services"]["redis"]
        self.variables = documented_variables()

    def test_redis_keeps_every_write_in_its_aof_on_a_volume(self):
        command = self.redis["command"]
        self.assertEqual(command[0], "redis-server")
        self.assertEqual(command[command.index("--appendonly") + 1], "yes")
        self.assertIn(command[command.index("--appendfsync") + 1], ("always", "everysec"))
        self.assertEqual(dict(v.split(":", 1) for v in self.redis["volumes"]), {"redis-data": "/data"})
        self.assertIn("redis-data", self.compose["volumes"])
        self.assertEqual(self.service["depends_on"]["redis"]["condition"], "service_healthy")

    def test_three_replicas_share_the_store_and_the_results_volume(self):
        self.assertEqual(self.service["deploy"]["replicas"], 3)
        self.assertNotIn("container_name", self.service, "a fixed name would allow one replica only")
        environment = self.service["environment"]
        for name in environment:
            self.assertIn(name, self.variables, f"{name} is not a variable flatcutd --help documents")
        self.assertEqual(environment["FLATCUT_STORE"], "redis://redis:6379/0")
        mounts = dict(volume.split(":", 1) for volume in self.service["volumes"])
        self.assertEqual(mounts, {"flatcut-results": environment["FLATCUT_RESULTS_DIR"]})
        self.assertNotIn("ports", self.service, "flatcutd is reached only through the proxy")
        self.assertGreater(int(self.service["stop_grace_period"].rstrip("s")), int(environment["FLATCUT_SHUTDOWN_GRACE_S"]))
        # Everything else as the single replica's: the same image, probe and limits.
        single = self.single["services"]["flatcutd"]
        for key in ("build", "image", "expose", "healthcheck", "restart"):
            self.assertEqual(self.service[key], single[key], key)
        for name, value in single["environment"].items():
            self.assertEqual(environment.get(name), value, name)

    def test_the_same_proxy_fronts_them(self):
        self.assertEqual(self.compose["services"]["proxy"], self.single["services"]["proxy"])


def depends_of(packages):
    """Every package the installed `packages` depend on, recursively (dpkg's Depends and Pre-Depends)."""
    found, todo = set(), list(packages)
    while todo:
        package = todo.pop()
        fields = subprocess.run(["dpkg-query", "-W", "-f=${Depends}, ${Pre-Depends}", package],
                                capture_output=True, text=True).stdout
        for alternative in fields.split(","):
            name = alternative.split("|")[0].strip().split(" ")[0].split(":")[0]
            if name and name not in found:
                found.add(name)
                todo.append(name)
    return found


def dockerfile_env():
    env = {}
    for instruction, argument in dockerfile_stages()[-1][2]:
        if instruction == "ENV":
            env.update(pair.split("=", 1) for pair in argument.split())
    return env


if __name__ == "__main__":
    unittest.main(verbosity=2)
