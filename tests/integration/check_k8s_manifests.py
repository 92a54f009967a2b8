"""Checks the rendered Kubernetes manifests (kubectl kustomize output on stdin) for what the
deployment relies on; prints one line per problem and exits 1 if there is any.
Usage: kubectl kustomize deploy/overlays/example | python3 check_k8s_manifests.py
"""
import re
import sys

import yaml

# Referenced by the manifests but created by the operator (docs/deployment.md).
EXTERNAL_SECRETS = {"acsmesh-tls"}

problems = []


def need(cond, what):
    if not cond:
        problems.append(what)
    return cond


def quantity_bytes(q):
    m = re.fullmatch(r"(\d+)(Ki|Mi|Gi|Ti)?", str(q))
    if not m:
        return None
    return int(m.group(1)) * {None: 1, "Ki": 1 << 10, "Mi": 1 << 20, "Gi": 1 << 30,
                              "Ti": 1 << 40}[m.group(2)]


docs = [d for d in yaml.safe_load_all(sys.stdin) if d]
by_kind = {}
for d in docs:
    by_kind.setdefault(d["kind"], []).append(d)
    need("namespace" in d["metadata"] or d["kind"] == "Namespace",
         f"{d['kind']}/{d['metadata']['name']}: no namespace")
names = {(d["kind"], d["metadata"]["name"]) for d in docs}


def one(kind, prefix):
    found = [d for d in by_kind.get(kind, []) if d["metadata"]["name"].startswith(prefix)]
    need(len(found) == 1, f"expected one {kind} named {prefix}*, found {len(found)}")
    return found[0] if found else None


dep = one("Deployment", "acsmesh-server")
cm = one("ConfigMap", "acsmesh-server")
env = cm["data"] if cm else {}
if dep:
    pod = dep["spec"]["template"]["spec"]
    labels = dep["spec"]["template"]["metadata"]["labels"]
    need(dep["spec"]["selector"]["matchLabels"].items() <= labels.items(),
         "Deployment selector does not match its pod labels")
    c = next((c for c in pod["containers"] if c["name"] == "acsmesh-server"), None)
    need(c is not None, "no acsmesh-server container")
    c = c or {}
    port = next((p["containerPort"] for p in c.get("ports", []) if p.get("name") == "grpc"), None)
    need(port is not None, "no grpc container port")
    need(env.get("ACSMESH_LISTEN", "").endswith(f":{port}"),
         f"ACSMESH_LISTEN {env.get('ACSMESH_LISTEN')} is not the grpc port {port}")
    for probe in ("startupProbe", "readinessProbe", "livenessProbe"):
        p = c.get(probe, {})
        need("grpc" in p and isinstance(p["grpc"].get("port"), int) and p["grpc"]["port"] == port,
             f"{probe} is not a native gRPC probe on port {port}")
    need(c.get("readinessProbe", {}).get("grpc", {}).get("service") == "acsmesh.v1.Remesher",
         "readinessProbe must check the acsmesh.v1.Remesher service (NOT_SERVING while draining)")
    need("service" not in c.get("livenessProbe", {}).get("grpc", {}),
         "livenessProbe should check the whole server (\"\"), not readiness")
    res = c.get("resources", {})
    for k in ("requests", "limits"):
        need({"cpu", "memory"} <= set(res.get(k, {})), f"resources.{k} needs cpu and memory")
    limit = quantity_bytes(res.get("limits", {}).get("memory"))
    budget = int(env.get("ACSMESH_MEMORY_BUDGET", "0"))
    need(limit is not None and budget > 0 and limit > budget,
         f"memory limit {res.get('limits', {}).get('memory')} must exceed ACSMESH_MEMORY_BUDGET {budget}")
    pre = c.get("lifecycle", {}).get("preStop", {}).get("exec", {}).get("command", [])
    need(pre[:1] == ["sleep"] and len(pre) == 2, f"preStop must be ['sleep', N], is {pre}")
    sleep = float(pre[1]) if len(pre) == 2 else 0
    drain = float(env.get("ACSMESH_DRAIN_DELAY", "nan"))
    grace = float(env.get("ACSMESH_GRACE_PERIOD", "nan"))
    tgps = pod.get("terminationGracePeriodSeconds", 30)
    need(tgps > sleep + drain + grace,
         f"terminationGracePeriodSeconds {tgps} must exceed preStop {sleep} + drain {drain} + "
         f"grace (longest remesh) {grace}")
    need(pod.get("securityContext", {}).get("runAsNonRoot") is True, "pods must run as non-root")
    refs = [e["configMapRef"]["name"] for e in c.get("envFrom", []) if "configMapRef" in e]
    need(cm is not None and refs == [cm["metadata"]["name"]],
         f"envFrom {refs} does not name the rendered ConfigMap")
    mounts = {m["name"]: m["mountPath"] for m in c.get("volumeMounts", [])}
    vols = {v["name"]: v for v in pod.get("volumes", [])}
    state = [n for n, v in vols.items() if "persistentVolumeClaim" in v]
    need(len(state) == 1 and mounts.get(state[0]) == env.get("ACSMESH_STATE_DIR"),
         "the state PVC must be mounted at ACSMESH_STATE_DIR")
    for n, v in vols.items():
        if "persistentVolumeClaim" in v:
            claim = v["persistentVolumeClaim"]["claimName"]
            pvc = [d for d in by_kind.get("PersistentVolumeClaim", [])
                   if d["metadata"]["name"] == claim]
            need(pvc and pvc[0]["spec"]["accessModes"] == ["ReadWriteMany"],
                 f"PVC {claim} missing or not ReadWriteMany (every replica shares the state)")
        if "secret" in v:
            need(("Secret", v["secret"]["secretName"]) in names,
                 f"secret {v['secret']['secretName']} is not rendered")
    tokens = env.get("ACSMESH_TOKENS_FILE", "")
    need(any(tokens.startswith(p.rstrip("/") + "/") for n, p in mounts.items()
             if "secret" in vols.get(n, {})), "ACSMESH_TOKENS_FILE is not on a Secret volume")

svc = one("Service", "acsmesh-server")
if svc and dep:
    need(svc["spec"].get("clusterIP") == "None", "acsmesh-server Service must be headless")
    need(svc["spec"]["selector"].items() <= labels.items(), "Service selector misses the pods")

hpa = one("HorizontalPodAutoscaler", "acsmesh-server")
if hpa:
    need(hpa["spec"]["scaleTargetRef"]["name"] == "acsmesh-server", "HPA does not target the server")
    need(hpa["spec"]["minReplicas"] >= 2, "HPA minReplicas < 2 leaves no replica for failover")
pdb = one("PodDisruptionBudget", "acsmesh-server")
if pdb and dep:
    need(pdb["spec"]["selector"]["matchLabels"].items() <= labels.items(), "PDB selector misses the pods")
    need("maxUnavailable" in pdb["spec"] or "minAvailable" in pdb["spec"], "PDB without a budget")

ecm = one("ConfigMap", "acsmesh-envoy")
if ecm and svc:
    envoy = yaml.safe_load(ecm["data"]["envoy.yaml"])
    clusters = envoy["static_resources"]["clusters"]
    cl = clusters[0]
    need(cl["lb_policy"] == "RING_HASH", "Envoy cluster is not RING_HASH")
    need(cl["type"] == "STRICT_DNS", "Envoy cluster must resolve the headless Service (STRICT_DNS)")
    need("http2_protocol_options" in cl["typed_extension_protocol_options"][
        "envoy.extensions.upstreams.http.v3.HttpProtocolOptions"]["explicit_http_config"],
        "Envoy upstream is not HTTP/2")
    sa = cl["load_assignment"]["endpoints"][0]["lb_endpoints"][0]["endpoint"]["address"][
        "socket_address"]
    need(sa["address"] == svc["metadata"]["name"] and sa["port_value"] == port,
         f"Envoy upstream {sa} is not the headless Service on port {port}")
    need(cl["health_checks"][0]["grpc_health_check"]["service_name"] == "acsmesh.v1.Remesher",
         "Envoy health check is not the gRPC health service")
    hcm = envoy["static_resources"]["listeners"][0]["filter_chains"][0]["filters"][0]["typed_config"]
    for vh in hcm["route_config"]["virtual_hosts"]:
        for r in vh["routes"]:
            route = r["route"]
            need(route.get("cluster") == cl["name"], "route to an unknown cluster")
            need({"header": {"header_name": "x-session-id"}} in route.get("hash_policy", []),
                 "route does not hash on x-session-id")
            need(route.get("timeout") == "0s", "route timeout must be 0s (long streams)")
            need("retry_policy" not in route, "route must not replay calls (no retry_policy)")

for p in problems:
    print("manifest check:", p)
print(f"manifest check: {len(docs)} objects, {len(problems)} problems")
sys.exit(1 if problems else 0)
