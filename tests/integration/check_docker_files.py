"""Static checks of docker/ (no Docker engine here): the Dockerfile's stages, the compose file
and the nginx image. Prints one line per problem, then the runtime stage's packages as
"runtime-packages: P...", the health check command as "healthcheck: ARG..." and the image's
GLIBC_TUNABLES as "glibc-tunables: T" for the caller to check against Debian and the built
binaries. Exit 1 on any problem.
Usage: check_docker_files.py REPO_ROOT
"""
import json
import re
import shlex
import sys

import yaml

root = sys.argv[1]
problems = []


def need(cond, what):
    if not cond:
        problems.append(what)


def instructions(path):
    """[(stage_name, INSTRUCTION, args)] with continuation lines joined."""
    text = re.sub(r"\\\n", " ", open(path).read())
    out, stage = [], None
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        op, _, args = line.partition(" ")
        op = op.upper()
        if op == "FROM":
            m = re.match(r"(\S+)(?:\s+AS\s+(\S+))?", args, re.I)
            stage = m.group(2) or m.group(1)
            need(m.group(1).startswith("debian:bookworm"), f"{path}: base {m.group(1)} is not bookworm")
        out.append((stage, op, args.strip()))
    return out


ins = instructions(f"{root}/docker/Dockerfile")
stages = [a for s, op, a in ins if op == "FROM"]
need(len(stages) == 2, f"Dockerfile: expected a build and a runtime stage, got {stages}")
build = [(op, a) for s, op, a in ins if s == "build"]
runtime = [(op, a) for s, op, a in ins if s == "runtime"]
build_runs = " ".join(a for op, a in build if op == "RUN")
need("bash scripts/setup.sh" in build_runs, "build stage must install with scripts/setup.sh")
need(re.search(r"bash scripts/build\.sh \S+ .*-DACSMESH_BUILD_SERVER=ON", build_runs) is not None,
     "build stage must build with scripts/build.sh ... -DACSMESH_BUILD_SERVER=ON")
need(any(op == "COPY" and "scripts/setup.sh" in a for op, a in build), "setup.sh not copied first")

runs = " ".join(a for op, a in runtime if op == "RUN")
m = re.search(r"apt-get install -y --no-install-recommends (.*?)(?:&&|$)", runs)
need(m is not None, "runtime stage: no apt-get install --no-install-recommends")
pkgs = m.group(1).split() if m else []
need(not any(p.endswith("-dev") for p in pkgs), f"runtime stage installs -dev packages: {pkgs}")
need("rm -rf /var/lib/apt/lists/*" in runs, "runtime stage keeps the apt lists")
copies = [a for op, a in runtime if op == "COPY"]
need(any("--from=build" in a and "bin/acsmesh-server" in a and "bin/acsmesh " in a + " "
         for a in copies), "runtime stage must copy acsmesh-server and acsmesh from the build stage")
users = [a for op, a in runtime if op == "USER"]
need(users and users[-1].split(":")[0] not in ("0", "root"), f"runtime user {users} is root")
need(any(op == "ENTRYPOINT" and json.loads(a) == ["acsmesh-server"] for op, a in runtime),
     "ENTRYPOINT must be acsmesh-server")
env = {}
for op, a in runtime:
    if op == "ENV":
        for kv in shlex.split(a):
            k, _, v = kv.partition("=")
            env[k] = v
state = env.get("ACSMESH_STATE_DIR")
need(state is not None, "ENV ACSMESH_STATE_DIR missing")
vols = [json.loads(a) for op, a in runtime if op == "VOLUME"]
need([state] in vols, f"state directory {state} is not a VOLUME ({vols})")
need(env.get("ACSMESH_LISTEN", "").startswith("0.0.0.0:"), "must listen on all interfaces")
need("glibc.malloc.hugetlb=1" in env.get("GLIBC_TUNABLES", "").split(":"),
     "GLIBC_TUNABLES must ask malloc for huge pages (glibc.malloc.hugetlb=1)")
port = env.get("ACSMESH_LISTEN", ":").rsplit(":", 1)[1]
hc = [a for op, a in runtime if op == "HEALTHCHECK"]
health = []
need(len(hc) == 1, "one HEALTHCHECK")
if hc:
    cmd = hc[0].split("CMD", 1)[1].strip()
    health = json.loads(cmd)
    need(health[:2] == ["acsmesh", "health"] and f"127.0.0.1:{port}" in health,
         f"HEALTHCHECK must run acsmesh health against 127.0.0.1:{port}: {health}")

compose = yaml.safe_load(open(f"{root}/docker/compose.yaml"))
services = compose["services"]
servers = [n for n, s in services.items() if s.get("image") == "acsmesh:dev"]
need(len(servers) == 2, f"compose: expected two acsmesh-server replicas, got {servers}")
mounts = {tuple(s.get("volumes", [])) for n, s in services.items() if n in servers}
need(len(mounts) == 1, "compose: the replicas must mount the same state volume")
for n in servers:
    e = services[n]["environment"]
    need(f"acsmesh-state:{e['ACSMESH_STATE_DIR']}" in services[n]["volumes"],
         f"compose {n}: the named state volume is not at ACSMESH_STATE_DIR")
    grace = float(e["ACSMESH_DRAIN_DELAY"]) + float(e["ACSMESH_GRACE_PERIOD"])
    stop = float(services[n]["stop_grace_period"].rstrip("s"))
    need(stop > grace, f"compose {n}: stop_grace_period {stop} <= drain + grace {grace}")
ng = services.get("nginx", {})
backends = ng.get("environment", {}).get("ACSMESH_BACKENDS", "").split()
need(sorted(backends) == sorted(f"{n}:{port}" for n in servers),
     f"compose nginx backends {backends} are not the replicas")
need(all(ng.get("depends_on", {}).get(n, {}).get("condition") == "service_healthy" for n in servers),
     "compose nginx must wait for healthy replicas")

ngx = instructions(f"{root}/docker/nginx/Dockerfile")
ngx_runs = " ".join(a for s, op, a in ngx if op == "RUN")
need("nginx-light" in ngx_runs, "the nginx image must use Debian's nginx-light (as the test)")
need(any(op == "COPY" and "acsmesh.conf.template" in a and "render-conf.sh" in a
         for s, op, a in ngx), "the nginx image must ship the tested template and renderer")
need(any(op == "USER" and a not in ("root", "0") for s, op, a in ngx), "nginx image runs as root")

for p in problems:
    print("docker check:", p)
print("runtime-packages:", " ".join(pkgs))
print("healthcheck:", " ".join(health))
print("glibc-tunables:", env.get("GLIBC_TUNABLES", ""))
sys.exit(1 if problems else 0)
