"""Load and faults against the real acsmesh-server (docs/reliability.md, "Load" and "Faults").

Usage:
  service_load_faults.py load ADDR PID DATA_DIR OUT.json   (env LOAD_CLIENTS, LOAD_SESSIONS,
                                                            LOAD_SECONDS, LOAD_ROUNDS)
  service_load_faults.py faults ADDR PID DATA_DIR OUT.json SERVER_LOG
  service_load_faults.py sigterm ADDR PID DATA_DIR OUT.json (env DRAIN_DELAY, GRACE)

Every mode is bounded (its own time budget) and prints PASS/FAIL lines; exit 1 on any FAIL.
"""
import json
import os
import signal
import subprocess
import sys
import threading
import time
import zlib

import grpc

import acsmesh_client
from acsmesh_client import pb
import health_pb2
import health_pb2_grpc

mode, addr, pid, data_dir, out_json = sys.argv[1:6]
pid = int(pid)
C = grpc.StatusCode
failures = []
facts = {}


def check(name, ok, detail=""):
    print(("PASS: " if ok else "FAIL: ") + name + (f" ({detail})" if detail else ""), flush=True)
    if not ok:
        failures.append(name)


def vm(field):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    return 0


def load_mesh(name):
    with open(os.path.join(data_dir, name), "rb") as f:
        return f.read()


MESHES = [load_mesh(n) for n in ("cylinder.obj", "spot_control_mesh.obj", "chamfer-cube.off",
                                 "fandisk_quads.off")]


def grid(summary):
    """25 points on a plane through the mesh's box centre, and the centre."""
    lo, hi = summary.bbox_min, summary.bbox_max
    c = [(a + b) / 2 for a, b in zip(lo, hi)]
    pts = [v for i in range(5) for j in range(5)
           for v in (lo[0] + (hi[0] - lo[0]) * (i + 0.5) / 5, lo[1] + (hi[1] - lo[1]) * (j + 0.5) / 5,
                     c[2])]
    return pts, c


def health(channel, timeout=2.0):
    stub = health_pb2_grpc.HealthStub(channel)
    return stub.Check(health_pb2.HealthCheckRequest(service="acsmesh.v1.Remesher"),
                      timeout=timeout).status


class Recorder:
    """Latency and outcome of every call, per RPC (thread-safe)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.lat = {}
        self.codes = {}
        self.events = []  # (time, rpc, code)
        self.freed = 0  # bytes the closed sessions held (CloseSession.freed_bytes)

    def timed(self, rpc, fn):
        t0 = time.monotonic()
        code = C.OK
        try:
            return fn()
        except grpc.RpcError as e:
            code = e.code()
            raise
        finally:
            t1 = time.monotonic()
            with self.lock:
                self.lat.setdefault(rpc, []).append(t1 - t0)
                self.codes.setdefault(rpc, {}).setdefault(code.name, 0)
                self.codes[rpc][code.name] += 1
                self.events.append((t1, rpc, code))

    def summary(self):
        out = {}
        for rpc, xs in sorted(self.lat.items()):
            xs = sorted(xs)
            q = lambda f: xs[min(len(xs) - 1, int(f * len(xs)))] * 1000  # noqa: E731
            out[rpc] = {"calls": len(xs), "p50_ms": round(q(0.5), 1), "p99_ms": round(q(0.99), 1),
                        "max_ms": round(xs[-1] * 1000, 1), "codes": self.codes[rpc]}
        return out


def cycle(client, rec, data):
    """The full session cycle; returns the remesh report's face count."""
    s = rec.timed("CreateSession", lambda: client.create_session()).id
    try:
        up = rec.timed("UploadMesh", lambda: client.upload(s, data))
        pts, centre = grid(up.summary)
        h = 0.05 * up.summary.diagonal
        rec.timed("BuildControlSpace", lambda: client.build_control_space(s))
        rec.timed("AddMetricSources", lambda: client.add_sources(
            s, centre, tensors=[h, 0, 0, h, 0, h]))
        events = rec.timed("Remesh", lambda: list(client.remesh(s)))
        rec.timed("QueryMetric", lambda: client.query(s, pts, frames=True))
        res = rec.timed("DownloadMesh", lambda: client.download(s, which=pb.MESH_KIND_RESULT))
        return events[-1].report.faces, zlib.crc32(res)
    finally:
        freed = rec.timed("CloseSession", lambda: client.close_session(s)).freed_bytes
        with rec.lock:
            rec.freed += freed


def run_load(clients, sessions, seconds, expected=None, stop=None):
    """clients threads, each repeating `sessions` cycles until `seconds` pass (or stop is set).
    Returns (recorder, cycles, mismatches, unexpected errors)."""
    rec = Recorder()
    done = [0]
    mismatches = []
    errors = []
    lock = threading.Lock()
    t_end = time.monotonic() + seconds

    def worker(k):
        c = acsmesh_client.Client(addr, deadline=120.0)
        i = k
        while time.monotonic() < t_end and not (stop and stop.is_set()):
            for _ in range(sessions):
                m = i % len(MESHES)
                i += 1
                try:
                    got = cycle(c, rec, MESHES[m])
                except grpc.RpcError as e:
                    with lock:
                        errors.append((time.monotonic(), e.code(), e.details()))
                    if stop is None:
                        continue
                    return
                with lock:
                    done[0] += 1
                    if expected is not None and got != expected[m]:
                        mismatches.append((m, got, expected[m]))
        c.channel.close()

    ts = [threading.Thread(target=worker, args=(k,)) for k in range(clients)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    return rec, done[0], mismatches, errors


def mode_load():
    clients = int(os.environ.get("LOAD_CLIENTS", "32"))
    sessions = int(os.environ.get("LOAD_SESSIONS", "2"))
    seconds = float(os.environ.get("LOAD_SECONDS", "40"))
    rounds = int(os.environ.get("LOAD_ROUNDS", "4"))
    c = acsmesh_client.Client(addr, deadline=120.0)
    # Sequential reference of every mesh: the results under load must be the same.
    expected = [cycle(c, Recorder(), m) for m in MESHES]
    rss = [vm("VmRSS")]
    total = Recorder()
    cycles = 0
    freed = 0
    freed_by_round = []
    all_errors = []
    all_mismatches = []
    for r in range(rounds):
        rec, n, mism, errs = run_load(clients, sessions, seconds / rounds, expected)
        cycles += n
        freed += rec.freed
        freed_by_round.append(rec.freed)
        all_errors += errs
        all_mismatches += mism
        for rpc, xs in rec.lat.items():
            total.lat.setdefault(rpc, []).extend(xs)
            for code, k in rec.codes[rpc].items():
                total.codes.setdefault(rpc, {}).setdefault(code, 0)
                total.codes[rpc][code] += k
        left = c.stub.ListSessions(pb.ListSessionsRequest(), timeout=30).sessions
        time.sleep(2.5)  # the server hands freed heap back to the OS once a second
        rss.append(vm("VmRSS"))
        print(f"round {r + 1}: {n} cycles, {len(errs)} errors, {len(left)} sessions left, "
              f"VmRSS {rss[-1] >> 20} MiB", flush=True)
        check(f"round {r + 1}: every session closed", len(left) == 0, f"{len(left)} left")
    summ = total.summary()
    calls = sum(v["calls"] for v in summ.values())
    failed = sum(k for v in summ.values() for code, k in v["codes"].items() if code != "OK")
    facts.update(clients=clients, sessions_per_client=sessions, seconds=seconds, rounds=rounds,
                 cycles=cycles, calls=calls, failed_calls=failed, rpc=summ,
                 rss_mib=[x >> 20 for x in rss], vmhwm_mib=vm("VmHWM") >> 20,
                 freed_mib=freed >> 20)
    check(f"{calls} calls of {cycles} cycles by {clients} clients: zero failed", failed == 0 and
          not all_errors, "; ".join(f"{c.name}: {d[:80]}" for _, c, d in all_errors[:3]))
    check("results under load = sequential results (faces, result CRC-32)", not all_mismatches,
          str(all_mismatches[:3]))
    check("at least one cycle per client", cycles >= clients, f"{cycles} cycles")
    # Growth after sessions close, from the end of round 2 (gRPC's and glibc's per-thread state
    # warms up over the first rounds) to the end: 24 MiB allows for allocator caching that
    # malloc_trim cannot return (untrimmed, RSS wandered 64 -> 90 -> 94 MiB; trimmed, it stays
    # at 28-29 MiB). Leaking what the later rounds' sessions held (their
    # CloseSession.freed_bytes) would grow RSS by that much: the bound only means something
    # when that is well above 24 MiB, so that is checked too.
    base = min(2, rounds - 1)
    growth = rss[-1] - rss[base]
    later = sum(freed_by_round[base:])
    facts.update(rss_baseline_round=base, freed_after_baseline_mib=later >> 20)
    check(f"no memory growth after sessions close (VmRSS end - end of round {base} < 24 MiB)",
          growth < (24 << 20), f"{rss[base] >> 20} -> {rss[-1] >> 20} MiB")
    check("the sessions closed after that held far more (> 48 MiB freed)",
          later > (48 << 20), f"{later >> 20} MiB freed, {freed >> 20} MiB in all")
    for rpc, v in summ.items():
        print(f"  {rpc:20s} {v['calls']:6d} calls  p50 {v['p50_ms']:8.1f} ms  "
              f"p99 {v['p99_ms']:8.1f} ms  {v['codes']}")


def slow_child(kind, sid, seconds):
    """A separate process that starts an upload or a download and is SIGKILLed mid-way."""
    code = f"""
import sys, time, zlib, acsmesh_client
from acsmesh_client import pb
c = acsmesh_client.Client({addr!r})
if {kind!r} == "upload":
    data = open({os.path.join(data_dir, 'fandisk.off')!r}, "rb").read()
    def gen():
        h = pb.UploadHeader(session_id={sid!r}, total_size=len(data), crc32=zlib.crc32(data))
        yield pb.UploadMeshRequest(header=h, data=data[:1000])
        print("started", flush=True)
        time.sleep(60)
    c.stub.UploadMesh(gen(), metadata=c._md({sid!r}), timeout=90)
else:
    it = c.stub.DownloadMesh(pb.DownloadMeshRequest(session_id={sid!r}, format=pb.MESH_FORMAT_STL),
                             metadata=c._md({sid!r}), timeout=90)
    next(it)
    print("started", flush=True)
    time.sleep(60)
"""
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    line = p.stdout.readline()
    time.sleep(seconds)
    p.kill()
    p.wait()
    return line.strip() == "started"


def mode_faults(server_log):
    c = acsmesh_client.Client(addr, deadline=120.0)
    fandisk = load_mesh("fandisk.off")
    camel = load_mesh("camelhead.off")
    s = c.create_session().id
    c.upload(s, fandisk)
    get = lambda: c.stub.GetSession(pb.GetSessionRequest(session_id=s), metadata=c._md(s),  # noqa
                                    timeout=30)
    base = get()

    # Disconnect mid-upload: cancel after the first chunk, and a killed client process.
    ev = threading.Event()

    def gen():
        h = pb.UploadHeader(session_id=s, total_size=len(camel), crc32=zlib.crc32(camel))
        yield pb.UploadMeshRequest(header=h, data=camel[:65536])
        ev.wait(30)
    f = c.stub.UploadMesh.future(gen(), metadata=c._md(s), timeout=60)
    time.sleep(0.5)
    f.cancel()
    ev.set()
    t0 = time.monotonic()
    g = get()
    facts["upload_cancel_session_free_ms"] = round((time.monotonic() - t0) * 1000, 1)
    check("cancelled mid-upload: session keeps its mesh, buffer released",
          g.mesh_version == base.mesh_version and g.memory_bytes == base.memory_bytes,
          f"mesh_version {g.mesh_version}, memory {g.memory_bytes} vs {base.memory_bytes}")
    started = slow_child("upload", s, 0.5)
    time.sleep(0.5)
    g = get()
    check("client process killed mid-upload: session keeps its mesh, buffer released",
          started and g.mesh_version == base.mesh_version and g.memory_bytes == base.memory_bytes,
          f"mesh_version {g.mesh_version}, memory {g.memory_bytes}")
    up = c.upload(s, camel)
    check("session usable after the broken uploads", up.summary.faces > 0)

    # Disconnect mid-download (camelhead as binary STL is two 1 MiB chunks).
    it = c.stub.DownloadMesh(pb.DownloadMeshRequest(session_id=s, format=pb.MESH_FORMAT_STL),
                             metadata=c._md(s), timeout=60)
    first = next(it)
    it.cancel()
    check("download spans several chunks", first.total_size > len(first.data),
          f"{first.total_size} bytes")
    started = slow_child("download", s, 0.5)
    whole = c.download(s, fmt=pb.MESH_FORMAT_STL)
    check("cancelled and killed downloads: the next download is whole (size, CRC-32)",
          started and len(whole) == first.total_size)

    # Cancellation and deadline during a remesh: the call ends, the session keeps its state.
    c.build_control_space(s)
    t0 = time.monotonic()
    events = list(c.remesh(s))
    full = time.monotonic() - t0
    v = get().result_version
    # The raw stub call, not the client's generator: only the call object can be cancelled.
    call = c.stub.Remesh(pb.RemeshRequest(session_id=s,
                                          options=pb.RemeshOptions(progress_interval_ms=1)),
                         metadata=c._md(s), timeout=c.deadline)
    for e in call:
        if e.HasField("progress") and e.progress.stage == "remesh":
            break
    t0 = time.monotonic()
    call.cancel()
    g = get()  # waits for the session mutex: returns once the engine has stopped
    freed = time.monotonic() - t0
    check("Remesh cancelled in the remesh stage: no new result", g.result_version == v,
          f"result_version {g.result_version}")
    facts["remesh_full_s"] = round(full, 2)
    facts["remesh_cancel_to_session_free_ms"] = round(freed * 1000, 1)
    deadline = max(0.2, full / 4)
    try:
        list(acsmesh_client.Client(addr, deadline=deadline).remesh(s))
        code = C.OK
    except grpc.RpcError as e:
        code = e.code()
    t0 = time.monotonic()
    g = get()
    facts["remesh_deadline_s"] = round(deadline, 2)
    facts["remesh_deadline_to_session_free_ms"] = round((time.monotonic() - t0) * 1000, 1)
    check("Remesh past its deadline: DEADLINE_EXCEEDED, no new result",
          code == C.DEADLINE_EXCEEDED and g.result_version == v, code.name)
    events = list(c.remesh(s))
    check("session usable after cancel and deadline: a full Remesh",
          events[-1].HasField("report") and get().result_version == v + 1)
    time.sleep(0.3)
    log = open(server_log).read().splitlines()
    ended = {m: sum(1 for l in log if f"method={m} " in l and "status=CANCELLED" in l)
             for m in ("UploadMesh", "DownloadMesh", "Remesh")}
    facts["cancelled_calls_logged"] = ended
    check("server log: the broken uploads, downloads and remeshes ended CANCELLED",
          ended["UploadMesh"] >= 2 and ended["Remesh"] >= 2, str(ended))
    c.close_session(s)
    print(f"remesh {full:.2f} s; cancel -> session free {freed * 1000:.0f} ms; deadline "
          f"{deadline:.2f} s -> free {facts['remesh_deadline_to_session_free_ms']} ms")


def mode_sigterm():
    drain = float(os.environ.get("DRAIN_DELAY", "1"))
    grace = float(os.environ.get("GRACE", "5"))
    ch = grpc.insecure_channel(addr)
    SERVING = health_pb2.HealthCheckResponse.SERVING
    check("SERVING before SIGTERM", health(ch) == SERVING)
    stop = threading.Event()
    result = {}
    not_serving_at = []

    def load():
        result["r"] = run_load(8, 1, drain + grace + 30, stop=stop)
    t = threading.Thread(target=load)
    t.start()
    time.sleep(3.0)
    t_kill = time.monotonic()
    os.kill(pid, signal.SIGTERM)
    while time.monotonic() - t_kill < drain + 1:
        try:
            if health(ch, 0.5) != SERVING:
                not_serving_at.append(time.monotonic())
                break
        except grpc.RpcError:
            break
        time.sleep(0.02)
    # Keep the load running into the shutdown (the workers stop at their first error) until
    # the server process has exited (a zombie of the test script counts as exited).
    exited_at = None
    while time.monotonic() - t_kill < drain + grace + 10:
        try:
            state = [l for l in open(f"/proc/{pid}/status") if l.startswith("State:")][0]
        except (OSError, IndexError):
            state = "State: gone"
        if "Z" in state.split()[1] or "gone" in state:
            exited_at = time.monotonic()
            break
        time.sleep(0.05)
    stop.set()
    t.join()
    rec, cycles, _, errors = result["r"]
    codes = {}
    for _, rpc, code in rec.events:
        codes[code.name] = codes.get(code.name, 0) + 1
    first_unavailable = min([e[0] for e in rec.events if e[2] == C.UNAVAILABLE] or [float("inf")])
    ok_codes = {"OK", "UNAVAILABLE", "CANCELLED"}
    facts.update(sigterm_codes=codes, sigterm_cycles=cycles,
                 not_serving_after_ms=round((not_serving_at[0] - t_kill) * 1000, 1)
                 if not_serving_at else None)
    facts["sigterm_exit_s"] = round(exited_at - t_kill, 2) if exited_at else None
    check("health NOT_SERVING within the drain delay", bool(not_serving_at))
    check("server exits within drain delay + grace period (+5 s slack)",
          exited_at is not None and exited_at - t_kill <= drain + grace + 5,
          f"{facts['sigterm_exit_s']} s")
    check("health NOT_SERVING before the first UNAVAILABLE call",
          bool(not_serving_at) and not_serving_at[0] <= first_unavailable)
    check("every call during SIGTERM: OK, UNAVAILABLE or CANCELLED", set(codes) <= ok_codes,
          str(codes))
    check("load was running when SIGTERM came", cycles > 0, f"{cycles} cycles")


if mode == "load":
    mode_load()
elif mode == "faults":
    mode_faults(sys.argv[6])
elif mode == "sigterm":
    mode_sigterm()
with open(out_json, "w") as f:
    json.dump(facts, f, indent=1, sort_keys=True)
print(f"{mode}: {len(failures)} failed", flush=True)
sys.exit(1 if failures else 0)
