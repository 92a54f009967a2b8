"""Hostile and bad input through the real acsmesh-server (docs/reliability.md, "Hostile input").

Usage: service_hostile.py ADDR EXPIRY_ADDR SERVER_PID DATA_DIR TOKEN_A TOKEN_B ROWS_FILE

ADDR: a server with tokens TOKEN_A and TOKEN_B, a small --memory-budget (BUDGET env, bytes),
--max-query-points QCAP, --max-sources-per-call SCAP and --transport-memory TRANSPORT (env);
EXPIRY_ADDR: a server with
--session-ttl 1 and no tokens. Every case sends one bad input and checks the status code and
that the message names the field or limit; around them, reference sessions of both tokens are
checksummed before and after (nothing they hold may change), and the server's VmHWM must stay
below its budget plus a fixed allowance. Writes one Markdown table row per case to ROWS_FILE.
"""
import math
import os
import random
import re
import struct
import sys
import threading
import time
import zlib

import grpc

import acsmesh_client
from acsmesh_client import pb

addr, expiry_addr, server_pid, data_dir, token_a, token_b, rows_file = sys.argv[1:8]
server_pid = int(server_pid)
BUDGET = int(os.environ["BUDGET"])
QCAP = int(os.environ["QCAP"])
SCAP = int(os.environ["SCAP"])
MAX_FACES = int(os.environ["MAX_FACES"])
TRANSPORT = int(os.environ["TRANSPORT"])
C = grpc.StatusCode
rng = random.Random(20261213)

alice = acsmesh_client.Client(addr, token=token_a, deadline=60.0)
bob = acsmesh_client.Client(addr, token=token_b, deadline=60.0)
# Raw channel allowing huge messages out and in (the server's own caps are what is tested).
raw_channel = grpc.insecure_channel(addr, options=[("grpc.max_send_message_length", -1),
                                                   ("grpc.max_receive_message_length", -1)])
raw_stub = acsmesh_client.pb_grpc.RemesherStub(raw_channel)

results = []  # (group, case, expected, got, ok)
failures = 0


def vm(field):
    for line in open(f"/proc/{server_pid}/status"):
        if line.startswith(field + ":"):
            return int(line.split()[1]) * 1024
    return 0


def alive():
    try:
        os.kill(server_pid, 0)
        return True
    except OSError:
        return False


def call(fn):
    """(code, message) of fn()."""
    try:
        fn()
        return C.OK, ""
    except grpc.RpcError as e:
        return e.code(), e.details() or ""


def record(group, name, expected, ok, got):
    global failures
    results.append((group, name, expected, got, ok))
    if os.environ.get("HOSTILE_TRACE"):
        print(f"  [{vm('VmHWM') >> 20} MiB] {group}: {name}: {got[:60]}", flush=True)
    if not ok:
        failures += 1
        print(f"FAIL: {group}: {name}: expected {expected}, got {got}", flush=True)


def expect(group, name, codes, pattern, fn):
    """fn must fail with one of codes (a code or a tuple) and a message matching pattern."""
    codes = codes if isinstance(codes, tuple) else (codes,)
    code, msg = call(fn)
    ok = code in codes and (pattern is None or re.search(pattern, msg, re.I) is not None)
    ok = ok and alive()
    shown = msg if len(msg) < 160 else msg[:157] + "..."
    record(group, name, "/".join(c.name for c in codes) + (f" ~ /{pattern}/" if pattern else ""),
           ok, f"{code.name}: {shown}")
    return code, msg


def md(token, sid=None):
    m = [("authorization", "Bearer " + token)]
    if sid is not None:
        m.append(("x-session-id", sid))
    return m


def upload_raw(client, messages, sid=None, token=token_a, stub=None):
    stub = stub or client.stub
    return stub.UploadMesh(iter(messages), metadata=md(token, sid), timeout=60)


def header(sid, data, fmt=pb.MESH_FORMAT_UNSPECIFIED, size=None, crc=None, name=""):
    return pb.UploadHeader(session_id=sid, format=fmt,
                           total_size=len(data) if size is None else size,
                           crc32=(zlib.crc32(data) & 0xFFFFFFFF) if crc is None else crc,
                           file_name=name)


def chunks(sid, data, chunk=65536, **kw):
    h = header(sid, data, **kw)
    out = [pb.UploadMeshRequest(header=h, data=data[:chunk])]
    for i in range(chunk, len(data), chunk):
        out.append(pb.UploadMeshRequest(data=data[i:i + chunk]))
    return out


def crc(b):
    return zlib.crc32(b) & 0xFFFFFFFF


# -- meshes ------------------------------------------------------------------------------------
CUBE_V = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
CUBE_F = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
          (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]


def obj(vs, fs):
    return ("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in vs) +
            "".join("f " + " ".join(str(i + 1) for i in f) + "\n" for f in fs)).encode()


def off(vs, fs):
    return (f"OFF\n{len(vs)} {len(fs)} 0\n" + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in vs) +
            "".join(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in fs)).encode()


def ply_ascii(vs, fs, nv=None):
    h = (f"ply\nformat ascii 1.0\nelement vertex {len(vs) if nv is None else nv}\n"
         "property float x\nproperty float y\nproperty float z\n"
         f"element face {len(fs)}\nproperty list uchar int vertex_indices\nend_header\n")
    return (h + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in vs) +
            "".join(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in fs)).encode()


def ply_binary(vs, fs):
    h = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(vs)}\n"
         "property double x\nproperty double y\nproperty double z\n"
         f"element face {len(fs)}\nproperty list uchar int vertex_indices\nend_header\n").encode()
    body = b"".join(struct.pack("<3d", *v) for v in vs)
    body += b"".join(struct.pack("<B3i", 3, *f) for f in fs)
    return h + body


def stl_binary(vs, fs, count=None):
    tris = [struct.pack("<12fH", 0, 0, 0, *vs[a], *vs[b], *vs[c], 0) for a, b, c in fs]
    return b"\0" * 80 + struct.pack("<I", len(fs) if count is None else count) + b"".join(tris)


def stl_ascii(vs, fs):
    s = "solid t\n"
    for a, b, c in fs:
        s += "facet normal 0 0 0\nouter loop\n"
        s += "".join(f"vertex {x!r} {y!r} {z!r}\n" for x, y, z in (vs[a], vs[b], vs[c]))
        s += "endloop\nendfacet\n"
    return (s + "endsolid t\n").encode()


WRITERS = {"OBJ": obj, "OFF": off, "PLY ascii": ply_ascii, "PLY binary": ply_binary,
           "STL binary": stl_binary, "STL ascii": stl_ascii}


def scaled(s, shift=(0, 0, 0)):
    return [(x * s + shift[0], y * s + shift[1], z * s + shift[2]) for x, y, z in CUBE_V]


def varint(n):
    out = b""
    while True:
        b = n & 0x7F
        n >>= 7
        out += bytes([b | (0x80 if n else 0)])
        if not n:
            return out


# -- reference sessions: checksummed before and after every hostile case -----------------------
fandisk = open(os.path.join(data_dir, "fandisk.off"), "rb").read()
cylinder = open(os.path.join(data_dir, "cylinder.obj"), "rb").read()
GRID = [c for i in range(4) for j in range(4) for c in (-0.3 + 0.2 * i, -0.3 + 0.2 * j, 0.05)]


def make_reference(client, data):
    s = client.create_session(gradation=1.8)
    client.upload(s.id, data)
    client.build_control_space(s.id)
    client.add_sources(s.id, [0, 0, 0.05], tensors=[0.02, 0, 0, 0.02, 0, 0.02])
    list(client.remesh(s.id))
    return s.id


def fingerprint(client, sid):
    """CRC-32s of everything the session holds, as the service returns it."""
    q = client.query(sid, GRID, frames=True)
    exp = b"".join(c.data for c in client.stub.ExportControlSpace(
        pb.ExportControlSpaceRequest(session_id=sid), metadata=client._md(sid), timeout=60))
    g = client.stub.GetSession(pb.GetSessionRequest(session_id=sid), metadata=client._md(sid),
                               timeout=60)
    return (crc(client.download(sid, fmt=pb.MESH_FORMAT_OBJ)),
            crc(client.download(sid, which=pb.MESH_KIND_RESULT, fmt=pb.MESH_FORMAT_OBJ)),
            crc(exp), crc(q.SerializeToString()),
            (g.mesh_version, g.control_space_version, g.result_version, g.memory_bytes))


ref_a = make_reference(alice, fandisk)
ref_b = make_reference(bob, cylinder)
before = (fingerprint(alice, ref_a), fingerprint(bob, ref_b))
rss_start = vm("VmRSS")
print(f"reference sessions ready; server VmRSS {rss_start >> 20} MiB", flush=True)

# A victim session whose mesh must survive every failed upload.
victim = alice.create_session().id
alice.upload(victim, cylinder)
victim_mesh = crc(alice.download(victim, fmt=pb.MESH_FORMAT_OBJ))
U = "upload stream"

# -- upload streams ----------------------------------------------------------------------------
expect(U, "empty stream (no message)", C.INVALID_ARGUMENT, "empty upload stream",
       lambda: upload_raw(alice, [], victim))
expect(U, "header only, no data (truncated)", C.INVALID_ARGUMENT, "truncated.*0 of",
       lambda: upload_raw(alice, [pb.UploadMeshRequest(header=header(victim, cylinder))], victim))
expect(U, "stream ends at half the declared bytes", C.INVALID_ARGUMENT, "truncated",
       lambda: upload_raw(alice, chunks(victim, cylinder, size=2 * len(cylinder)), victim))
expect(U, "one byte more than declared", C.INVALID_ARGUMENT, "exceeds header.total_size",
       lambda: upload_raw(alice, chunks(victim, cylinder + b"\n", size=len(cylinder)), victim))
expect(U, "header.total_size = 0", C.INVALID_ARGUMENT, "total_size is 0",
       lambda: upload_raw(alice, chunks(victim, cylinder, size=0), victim))
expect(U, "header.total_size = 2^64-1", C.RESOURCE_EXHAUSTED, "max-upload-bytes",
       lambda: upload_raw(alice, chunks(victim, cylinder, size=2**64 - 1), victim))
expect(U, "declared size over the free memory budget", C.RESOURCE_EXHAUSTED, "memory-budget",
       lambda: upload_raw(alice, chunks(victim, cylinder, size=BUDGET), victim))
big = fandisk.split(b"\n", 1)[0] + b"\n" + b"# padding\n" * 110000 + fandisk.split(b"\n", 1)[1]
other = alice.create_session().id
code, _ = call(lambda: upload_raw(alice, chunks(other, big, chunk=1 << 20), other))
record(U, "chunks of exactly 1 MiB", "OK", code == C.OK, code.name)
alice.close_session(other)
expect(U, "a chunk of 1 MiB + 1 byte", C.INVALID_ARGUMENT, "1 MiB",
       lambda: upload_raw(alice, chunks(victim, big, chunk=(1 << 20) + 1), victim))
huge_chunk = b"\0" * (40 << 20)
# Within --transport-memory gRPC takes the whole message, then refuses it; past it (other calls
# holding transport memory) it resets the stream: ENHANCE_YOUR_CALM = error code 11.
expect(U, "one 40 MiB message (over gRPC's receive limit)", C.RESOURCE_EXHAUSTED,
       "larger than max|error code 11",
       lambda: upload_raw(alice, [pb.UploadMeshRequest(header=header(victim, huge_chunk),
                                                       data=huge_chunk)], victim,
                          stub=raw_stub))
del huge_chunk
expect(U, "CRC-32 of the header wrong", C.DATA_LOSS, "CRC-32",
       lambda: upload_raw(alice, chunks(victim, cylinder, crc=crc(cylinder) ^ 1), victim))
flipped = bytearray(cylinder)
flipped[len(flipped) // 2] ^= 0x01
expect(U, "one body bit flipped in transit", C.DATA_LOSS, "CRC-32",
       lambda: upload_raw(alice, chunks(victim, bytes(flipped), crc=crc(cylinder)), victim))
rep = chunks(victim, cylinder, chunk=4096)
rep[2].header.CopyFrom(header(victim, cylinder))
expect(U, "header repeated in message 2", C.INVALID_ARGUMENT, "repeats the header",
       lambda: upload_raw(alice, rep, victim))
expect(U, "header.format = 99", C.INVALID_ARGUMENT, "header.format",
       lambda: upload_raw(alice, chunks(victim, cylinder, fmt=99), victim))
expect(U, "OFF bytes declared as PLY", C.INVALID_ARGUMENT, "ply",
       lambda: upload_raw(alice, chunks(victim, fandisk, fmt=pb.MESH_FORMAT_PLY), victim))
expect(U, "x-session-id differs from header.session_id", C.INVALID_ARGUMENT, "x-session-id",
       lambda: upload_raw(alice, chunks(victim, cylinder), ref_a))
long_name = "n" * 100000
code, msg = expect(U, "100 kB file_name on bad bytes (echo bounded)", C.INVALID_ARGUMENT,
                   None, lambda: upload_raw(alice, chunks(victim, b"garbage!", name=long_name),
                                            victim))
record(U, "  ... message shorter than 1 kB", "< 1000 chars", len(msg) < 1000, f"{len(msg)} chars")


def interleaved(targets):
    """Uploads (sid, data) pairs at once, their chunks alternating on the wire (stream 0's
    message 0, stream 1's message 0, stream 0's message 1, ...). A stream the server does not
    read (its session is busy) stops the turn only for 2 s, then the others go on."""
    msgs = [chunks(sid, data, chunk=8192) for sid, data in targets]
    order = [k for j in range(max(map(len, msgs))) for k in range(len(msgs)) if j < len(msgs[k])]
    turn = threading.Condition()
    pos = [0]
    out = [None] * len(targets)

    def gen(k):
        for m in msgs[k]:
            with turn:
                turn.wait_for(lambda: pos[0] >= len(order) or order[pos[0]] == k, timeout=2)
                if pos[0] < len(order) and order[pos[0]] == k:
                    pos[0] += 1
                else:  # out of turn: drop this message's slot from the order
                    order.remove(k)
                turn.notify_all()
            yield m

    def run(k):
        sid = targets[k][0]
        try:
            out[k] = (C.OK, alice.stub.UploadMesh(gen(k), metadata=alice._md(sid), timeout=30))
        except grpc.RpcError as e:
            out[k] = (e.code(), e.details())
    ts = [threading.Thread(target=run, args=(k,)) for k in range(len(targets))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    return out


s1, s2 = alice.create_session().id, alice.create_session().id
r = interleaved([(s1, fandisk), (s2, cylinder)])
ok = all(c == C.OK for c, _ in r) and r[0][1].received_bytes == len(fandisk) and \
    r[1][1].received_bytes == len(cylinder) and r[0][1].summary.faces == 12946 and \
    r[1][1].summary.faces != 12946
record(U, "two sessions' uploads interleaved chunk by chunk", "both OK, each its own mesh", ok,
       " ".join(c.name for c, _ in r))
v0 = alice.stub.GetSession(pb.GetSessionRequest(session_id=s1), metadata=alice._md(s1)).mesh_version
r = interleaved([(s1, cylinder), (s1, fandisk)])
g = alice.stub.GetSession(pb.GetSessionRequest(session_id=s1), metadata=alice._md(s1))
ok = all(c == C.OK for c, _ in r) and g.mesh_version == v0 + 2 and \
    g.mesh_faces == max(r, key=lambda x: x[1].mesh_version)[1].summary.faces
record(U, "two uploads into one session interleaved", "both OK (serialized), the later wins",
       ok, f"{[c.name for c, _ in r]} mesh_version {v0}->{g.mesh_version}")

# Slow uploads holding their buffers: the budget refuses the one past it; cancelling frees all.
hold = threading.Event()
slow = []
declared = BUDGET // 6


def slow_upload(sid):
    def gen():
        yield pb.UploadMeshRequest(header=header(sid, b"x", size=declared, crc=0), data=b"o")
        hold.wait(60)
    f = alice.stub.UploadMesh.future(gen(), metadata=alice._md(sid), timeout=90)
    slow.append(f)


slow_ids = [alice.create_session().id for _ in range(8)]
for sid in slow_ids:
    slow_upload(sid)
    time.sleep(0.15)


def refused():
    return [f for f in slow if f.done() and f.code() == C.RESOURCE_EXHAUSTED]


# Polled, not slept: on a loaded machine the refusals can take longer than a fixed pause.
poll_until = time.monotonic() + 20
while not refused() and time.monotonic() < poll_until:
    time.sleep(0.1)
time.sleep(0.5)  # stragglers past the first refusal
failed = refused()
ok = 1 <= len(failed) <= 4 and all("memory-budget" in f.details() for f in failed)
record(U, "8 slow uploads each declaring budget/6", "RESOURCE_EXHAUSTED ~ /memory-budget/ past the "
       "budget", ok, f"{len(failed)} of 8 refused")
for f in slow:
    f.cancel()
hold.set()


def held_memory():
    return [alice.stub.GetSession(pb.GetSessionRequest(session_id=s),
                                  metadata=alice._md(s)).memory_bytes for s in slow_ids]


poll_until = time.monotonic() + 20
mem = held_memory()
while max(mem) > 0 and time.monotonic() < poll_until:
    time.sleep(0.2)
    mem = held_memory()
record(U, "  ... cancelled uploads release their buffers", "memory_bytes 0", max(mem) == 0,
       f"max memory_bytes {max(mem)}")
for s in slow_ids + [s1, s2]:
    alice.close_session(s)

# -- random bytes as every format --------------------------------------------------------------
R = "random bytes"
prefixes = {pb.MESH_FORMAT_UNSPECIFIED: b"", pb.MESH_FORMAT_DRACO: b"DRACO\x02\x02\x01",
            pb.MESH_FORMAT_OBJ: b"v ", pb.MESH_FORMAT_PLY: b"ply\nformat ",
            pb.MESH_FORMAT_OFF: b"OFF\n", pb.MESH_FORMAT_STL: b"solid "}
tried = 0
bad = []
for fmt, prefix in prefixes.items():
    for size in (1, 7, 100, 4096, 300000):
        for with_prefix in (False, True):
            blob = (prefix if with_prefix else b"") + rng.randbytes(size)
            for declared_fmt in (fmt, pb.MESH_FORMAT_UNSPECIFIED):
                tried += 1
                code, msg = call(lambda: upload_raw(alice, chunks(victim, blob, fmt=declared_fmt),
                                                    victim))
                if code not in (C.INVALID_ARGUMENT, C.RESOURCE_EXHAUSTED) or not alive():
                    bad.append(f"{pb.MeshFormat.Name(fmt)} {size} B: {code.name} {msg[:80]}")
record(R, f"{tried} random blobs (6 formats, 5 sizes, with/without magic, declared/sniffed)",
       "INVALID_ARGUMENT or RESOURCE_EXHAUSTED, never another code", not bad,
       "; ".join(bad[:3]) or f"all {tried} refused")
for name in sorted(os.listdir(os.path.join(data_dir, "bad", "draco"))):
    if name.endswith(".drc"):
        blob = open(os.path.join(data_dir, "bad", "draco", name), "rb").read()
        expect(R, f"crafted Draco tests/data/bad/draco/{name}",
               (C.INVALID_ARGUMENT, C.RESOURCE_EXHAUSTED), "draco|limit|byte|type",
               lambda: upload_raw(alice, chunks(victim, blob), victim))

# -- bad meshes --------------------------------------------------------------------------------
M = "bad mesh"
for bad_value in ("nan", "inf"):
    vs = list(scaled(1.0))
    vs[3] = (float(bad_value), 1.0, 1.0)
    for fname, w in WRITERS.items():
        expect(M, f"{bad_value.upper()} coordinate ({fname})", C.INVALID_ARGUMENT,
               "nan|inf|finite", lambda: upload_raw(alice, chunks(victim, w(vs, CUBE_F)), victim))
for fname, w in WRITERS.items():
    expect(M, f"0 faces ({fname})", C.INVALID_ARGUMENT, "no faces|no face|empty|nothing",
           lambda: upload_raw(alice, chunks(victim, w(scaled(1.0), [])), victim))
tiny_body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
declared = {
    "OFF": f"OFF\n100000000 1 0\n{tiny_body}".encode(),
    "PLY ascii": ply_ascii(scaled(1.0)[:3], [(0, 1, 2)], nv=100000000),
    "PLY binary": ply_binary(scaled(1.0)[:3], [(0, 1, 2)]).replace(b"vertex 3", b"vertex 100000000"),
    "STL binary": stl_binary(scaled(1.0), CUBE_F[:1], count=100000000),
    "Draco (sequential, 1e8 points)": b"DRACO\x02\x02\x01\x00\x00\x00" + varint(1) +
    varint(100000000) + b"\0" * 24,
    "Draco (edgebreaker, 1e8 vertices)": b"DRACO\x02\x02\x01\x01\x00\x00\x00" + varint(100000000)
    + varint(1) + b"\x01" + varint(1) + varint(0) + b"\0" * 24,
}
hwm0 = vm("VmHWM")
for fname, blob in declared.items():
    fmt = pb.MESH_FORMAT_STL if fname.startswith("STL") else pb.MESH_FORMAT_UNSPECIFIED
    expect(M, f"10^8 declared vertices, tiny body ({fname})",
           (C.RESOURCE_EXHAUSTED, C.INVALID_ARGUMENT), "100000000|limit|truncated|ends",
           lambda: upload_raw(alice, chunks(victim, blob, fmt=fmt), victim))
record(M, "  ... no allocation for the declared counts", "VmHWM +< 64 MiB",
       vm("VmHWM") - hwm0 < (64 << 20), f"+{(vm('VmHWM') - hwm0) >> 20} MiB")
# OBJ declares nothing: face indices far beyond the vertices instead.
expect(M, "OBJ face index 10^8 with 3 vertices", C.INVALID_ARGUMENT, "index|range|vertex",
       lambda: upload_raw(alice, chunks(victim, b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 100000000\n"),
                          victim))
for fname, fmt, blob in [
        ("OFF", pb.MESH_FORMAT_OFF, b"OFF\n3 1 0\n1e99999" + b"\xff\xfe" * 50000 + b" 0 0\n"),
        ("OBJ", pb.MESH_FORMAT_OBJ, b"v 1e99999" + b"\xc3\x28" * 50000 + b" 0 0\nf 1 1 1\n"),
        ("OFF header", pb.MESH_FORMAT_OFF, b"4OFF" + b"\xff" * 100000 + b"\n"),
        ("PLY header", pb.MESH_FORMAT_PLY, b"ply\nformat " + b"\xff\xfe" * 50000 + b"\n")]:
    code, msg = expect(M, f"{fname}: a 100 kB token of binary bytes", C.INVALID_ARGUMENT, None,
                       lambda: upload_raw(alice, chunks(victim, blob, fmt=fmt), victim))
    record(M, "  ... message bounded and printable", "< 1000 printable chars",
           len(msg) < 1000 and msg.isprintable(), f"{len(msg)} chars")
expect(M, "only zero-area faces", C.INVALID_ARGUMENT, "degenerate|no usable",
       lambda: upload_raw(alice, chunks(victim, obj([(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)],
                                                    [(0, 1, 2), (1, 2, 3)])), victim))


def full_cycle(client, data):
    """Upload, build, remesh, query, download; returns (ok, detail)."""
    s = client.create_session().id
    try:
        up = client.upload(s, data)
        client.build_control_space(s)
        ev = list(client.remesh(s))
        q = client.query(s, [0.5, 0.5, 0.5], frames=True)
        res = client.download(s, which=pb.MESH_KIND_RESULT, fmt=pb.MESH_FORMAT_OBJ)
        rep = ev[-1].report
        finite = all(math.isfinite(x) for x in list(q.tensors) + list(q.sizes))
        return (rep.faces > 0 and finite and len(res) > 0,
                f"OK: {up.summary.faces} -> {rep.faces} faces, min angle "
                f"{rep.min_angle_degrees:.1f}°", up, q, res)
    except grpc.RpcError as e:
        return False, f"{e.code().name}: {e.details()[:120]}", None, None, None
    finally:
        client.close_session(s)


cube_zero = obj(scaled(1.0) + [(0, 0, 0), (0.5, 0, 0)], CUBE_F + [(0, 8, 9)])
ok, detail, up, _, _ = full_cycle(alice, cube_zero)
record(M, "cube + one zero-area face", "OK, the face dropped by preprocessing",
       ok and up.summary.faces == 12, detail)
two = obj(scaled(1.0) + scaled(1.0, (0.5, 0.3, 0.2)), CUBE_F + [tuple(i + 8 for i in f)
                                                               for f in CUBE_F])
ok, detail, up, _, _ = full_cycle(alice, two)
record(M, "self-intersecting (two interpenetrating cubes)", "OK full cycle (no repair needed)",
       ok, detail)
folded = list(scaled(1.0))
folded[7] = (-0.5, -0.5, -0.5)  # a corner pushed through the opposite one: faces cross
ok, detail, _, _, _ = full_cycle(alice, obj(folded, CUBE_F))
record(M, "self-intersecting (a folded cube)", "OK full cycle", ok, detail)
q_unit = None
for s in (1.0, 1e30, 1e-30):
    ok, detail, up, q, res = full_cycle(alice, obj(scaled(s), CUBE_F))
    if s == 1.0:
        q_unit = q
        record(M, "unit cube (reference)", "OK", ok, detail)
        continue
    same = ok and q_unit is not None and all(
        abs(a / s - b) <= 1e-6 * abs(b) + 1e-12 for a, b in zip(q.sizes, q_unit.sizes))
    coords = [float(t) for line in res.decode().splitlines() if line.startswith("v ")
              for t in line.split()[1:4]] if ok else [0]
    in_box = ok and max(abs(c) for c in coords) <= 1.01 * s and max(abs(c) for c in coords) > 0.5 * s
    record(M, f"cube scaled by {s:g}", "OK full cycle, sizes scale with the mesh",
           ok and same and in_box, detail + ("" if same else " (sizes not scaled)"))
for s in (1e200, 1e-200):
    s_id = alice.create_session().id
    code, msg = call(lambda: (alice.upload(s_id, obj(scaled(s), CUBE_F)),
                              alice.build_control_space(s_id), list(alice.remesh(s_id))))
    record(M, f"cube scaled by {s:g} (beyond the supported 1e-64..1e64)",
           "INVALID_ARGUMENT ~ /outside the supported .*: rescale the coordinates/",
           code == C.INVALID_ARGUMENT and "rescale the coordinates" in msg and alive(),
           f"{code.name}: {msg[:160]}")
    alice.close_session(s_id)

# -- parameters at and beyond every bound ------------------------------------------------------
P = "parameters"
DOUBLES = ["h_min", "h_max", "curvature_ratio", "max_anisotropy", "gradation", "chord_tolerance",
           "h_min_relative", "h_max_relative", "chord_tolerance_relative"]
for f in DOUBLES:
    for v in (-1.0, float("nan"), float("inf"), -0.0 - 1e-300):
        expect(P, f"CreateSession {f} = {v!r}", C.INVALID_ARGUMENT, f"parameters.{f}",
               lambda: alice.create_session(**{f: v}))
for f, v, code, pat in [("gradation", 1.0, C.INVALID_ARGUMENT, "gradation"),
                        ("gradation", 1.0000001, C.OK, None),
                        ("max_anisotropy", 0.999, C.INVALID_ARGUMENT, "max_anisotropy"),
                        ("max_anisotropy", 1.0, C.OK, None),
                        ("method", 99, C.INVALID_ARGUMENT, "method"),
                        ("reuse", 99, C.INVALID_ARGUMENT, "reuse")]:
    if code == C.OK:
        c2, m2 = call(lambda: alice.close_session(alice.create_session(**{f: v}).id))
        record(P, f"CreateSession {f} = {v!r} (at the bound)", "OK", c2 == C.OK, c2.name)
    else:
        expect(P, f"CreateSession {f} = {v!r}", code, pat, lambda: alice.create_session(**{f: v}))
expect(P, "CreateSession h_min 0.2 > h_max 0.1", C.INVALID_ARGUMENT, "h_min.*h_max",
       lambda: alice.create_session(h_min=0.2, h_max=0.1))
c2, _ = call(lambda: alice.close_session(alice.create_session(h_min=0.1, h_max=0.1).id))
record(P, "CreateSession h_min = h_max (at the bound)", "OK", c2 == C.OK, c2.name)
p = alice.create_session().id
p_box = alice.upload(p, cylinder).summary


def set_params(sid, **kw):
    req = pb.SetParametersRequest(session_id=sid, parameters=pb.SessionParameters(**kw))
    req.update_mask.paths.extend(kw.keys())
    return alice.stub.SetParameters(req, metadata=alice._md(sid), timeout=60)


expect(P, "SetParameters h_min_relative 0.9 > default h_max (0.5 D)", C.INVALID_ARGUMENT, "h_min",
       lambda: set_params(p, h_min_relative=0.9))
expect(P, "SetParameters unknown mask path", C.INVALID_ARGUMENT, "not a SessionParameters",
       lambda: alice.stub.SetParameters(pb.SetParametersRequest(
           session_id=p, update_mask={"paths": ["x" * 5000]}), metadata=alice._md(p)))
expect(P, "BuildControlSpace method = 99", C.INVALID_ARGUMENT, "method",
       lambda: alice.stub.BuildControlSpace(pb.BuildControlSpaceRequest(session_id=p, method=99),
                                            metadata=alice._md(p)))
alice.build_control_space(p)
for opt, v, pat in [("draco_position_bits", 21, "0..20"), ("draco_position_bits", 30, "0..20"),
                    ("draco_position_bits", -1, "0..20"),
                    ("max_iterations", 1001, "0..1000"), ("max_iterations", -1, "0..1000"),
                    ("result_format", 99, "result_format")]:
    expect(P, f"Remesh options.{opt} = {v}", C.INVALID_ARGUMENT, pat,
           lambda: list(alice.remesh(p, **{opt: v})))
hwm0 = vm("VmHWM")
c2, _ = call(lambda: list(alice.remesh(p, draco_position_bits=20, progress_interval_ms=2**32 - 1)))
record(P, "Remesh draco_position_bits = 20, progress_interval_ms = 2^32-1 (at the bounds)",
       "OK, VmHWM +< 64 MiB", c2 == C.OK and vm("VmHWM") - hwm0 < (64 << 20),
       f"{c2.name}, +{(vm('VmHWM') - hwm0) >> 20} MiB")
for kw, pat in [({"draco_position_bits": 21}, "0..20"), ({"draco_position_bits": 30}, "0..20"),
                ({"which": 99}, "enum"),
                ({"format": 99}, "enum")]:
    expect(P, f"DownloadMesh {kw}", C.INVALID_ARGUMENT, pat,
           lambda: list(alice.stub.DownloadMesh(pb.DownloadMeshRequest(session_id=p, **kw),
                                                metadata=alice._md(p))))
expect(P, "ExportControlSpace format = 99", C.INVALID_ARGUMENT, "format",
       lambda: list(alice.stub.ExportControlSpace(pb.ExportControlSpaceRequest(session_id=p,
                                                                               format=99),
                                                  metadata=alice._md(p))))
expect(P, "QueryMetric interpolation = 99", C.INVALID_ARGUMENT, "interpolation",
       lambda: alice.stub.QueryMetric(pb.QueryMetricRequest(session_id=p, points=[0, 0, 0],
                                                            interpolation=99),
                                      metadata=alice._md(p)))

# Sizes within the documented ranges but far below the mesh's scale: 1e-5 D everywhere asks
# for ~10^10 triangles. Remesh must refuse at the mesh cap, not grow until memory runs out.
tiny = alice.create_session(h_min_relative=1e-5, h_max_relative=1e-5).id
alice.upload(tiny, cylinder)
alice.build_control_space(tiny)
hwm0 = vm("VmHWM")
expect(P, "Remesh with h_min = h_max = 1e-5 D (~10^10 faces asked)", C.RESOURCE_EXHAUSTED,
       "max_vertices|vertices", lambda: list(alice.remesh(tiny)))
record(P, "  ... memory while refusing", "VmHWM +< 256 MiB", vm("VmHWM") - hwm0 < (256 << 20),
       f"+{(vm('VmHWM') - hwm0) >> 20} MiB")
g = alice.stub.GetSession(pb.GetSessionRequest(session_id=tiny), metadata=alice._md(tiny))
record(P, "  ... session unchanged (no result)", "has_result false", not g.has_result,
       f"has_result {g.has_result}")
alice.close_session(tiny)

# -- metric sources that are not SPD and other bad sources -------------------------------------
S = "metric sources"
ctr = [0.0, 0.0, 0.0]
for name, t in [("negative eigenvalue", [1, 0, 0, -1, 0, 1]), ("zero tensor", [0] * 6),
                ("indefinite (off-diagonal)", [1, 2, 0, 1, 0, 1]),
                ("NaN entry", [1, 0, float("nan"), 1, 0, 1]),
                ("Inf entry", [float("inf"), 0, 0, 1, 0, 1]),
                ("semi-definite (rank 2)", [1, 0, 0, 1, 0, 0])]:
    expect(S, f"tensor {name}", C.INVALID_ARGUMENT, "tensors",
           lambda: alice.add_sources(p, ctr, tensors=t))
for name, t in [("tiny SPD (1e-300)", [1e-300, 0, 0, 1e-300, 0, 1e-300]),
                ("huge SPD (1e300)", [1e300, 0, 0, 1e300, 0, 1e300])]:
    code, msg = call(lambda: alice.add_sources(p, ctr, tensors=t))
    qc, qm = call(lambda: alice.query(p, ctr, frames=True))
    q = alice.query(p, ctr, frames=True) if qc == C.OK else None
    finite = q is not None and all(math.isfinite(x) and x > 0 for x in q.sizes)
    record(S, f"tensor {name}", "OK (clamped to h_min/h_max) or INVALID_ARGUMENT; field finite",
           code in (C.OK, C.INVALID_ARGUMENT) and finite, f"{code.name}: {msg[:80]}")
I3 = [1, 0, 0, 0, 1, 0, 0, 0, 1]
for name, sz, d, pat in [("size 0", [0, 1, 1], I3, "sizes"), ("size -1", [-1, 1, 1], I3, "sizes"),
                         ("size NaN", [float("nan"), 1, 1], I3, "sizes"),
                         ("directions NaN", [1, 1, 1], [float("nan")] + I3[1:], "orthonormal"),
                         ("directions not orthonormal", [1, 1, 1], [1, 0, 0, 1, 0, 0, 0, 0, 1],
                          "orthonormal")]:
    expect(S, f"frame {name}", C.INVALID_ARGUMENT, pat,
           lambda: alice.add_sources(p, ctr, sizes=sz, directions=d))
for name, kw, pat in [("tensors and frames both", dict(tensors=[1, 0, 0, 1, 0, 1], sizes=[1, 1, 1],
                                                       directions=I3), "either"),
                      ("neither tensors nor frames", {}, "either"),
                      ("5 tensor numbers for 1 point", dict(tensors=[1, 0, 0, 1, 0]), "tensors")]:
    expect(S, name, C.INVALID_ARGUMENT, pat, lambda: alice.add_sources(p, ctr, **kw))
expect(S, "points empty", C.INVALID_ARGUMENT, "empty", lambda: alice.add_sources(p, [], tensors=[]))
expect(S, "4 point numbers", C.INVALID_ARGUMENT, "3 per source",
       lambda: alice.add_sources(p, [0, 0, 0, 0], tensors=[1, 0, 0, 1, 0, 1]))
expect(S, "NaN point", C.INVALID_ARGUMENT, "NaN", lambda: alice.add_sources(
    p, [float("nan"), 0, 0], tensors=[1, 0, 0, 1, 0, 1]))
expect(S, "point 1e6 outside the box", C.INVALID_ARGUMENT, "outside|box",
       lambda: alice.add_sources(p, [1e6, 0, 0], tensors=[1, 0, 0, 1, 0, 1]))
n = SCAP + 1
expect(S, f"{n} sources (cap + 1)", C.RESOURCE_EXHAUSTED, "max-sources-per-call",
       lambda: alice.add_sources(p, [0.0] * (3 * n), tensors=[1, 0, 0, 1, 0, 1] * n))

# Sources that refine the field until it outgrows the budget: the call that passes it fails
# RESOURCE_EXHAUSTED and the session is left consistent (field dropped, memory accounted).
B = "memory budget"
g0 = alice.stub.GetSession(pb.GetSessionRequest(session_id=p), metadata=alice._md(p))
code, msg, calls = C.OK, "", 0
while code == C.OK and calls < 40:
    pts = [rng.uniform(p_box.bbox_min[k % 3], p_box.bbox_max[k % 3]) for k in range(3 * SCAP)]
    code, msg = call(lambda: alice.add_sources(p, pts, tensors=[1e-9, 0, 0, 1e-9, 0, 1e-9] * SCAP))
    calls += 1
g = alice.stub.GetSession(pb.GetSessionRequest(session_id=p), metadata=alice._md(p))
record(B, f"AddMetricSources of {SCAP} finest sources per call until past the budget",
       "RESOURCE_EXHAUSTED ~ /memory-budget/ after some calls", code == C.RESOURCE_EXHAUSTED and
       "memory-budget" in msg, f"{code.name} after {calls} calls: {msg[:100]}")
record(B, "  ... the session stays consistent: field dropped, its memory released",
       "has_control_space false, memory_bytes = mesh only",
       not g.has_control_space and g.memory_bytes <= g0.memory_bytes,
       f"has_control_space {g.has_control_space}, memory {g.memory_bytes} (was {g0.memory_bytes} "
       f"with the field)")
alice.build_control_space(p)
record(B, "  ... BuildControlSpace works again", "OK", True, "OK")

# -- queries -----------------------------------------------------------------------------------
Q = "query points"
expect(Q, f"{QCAP + 1} points (cap + 1)", C.RESOURCE_EXHAUSTED, "max-query-points",
       lambda: alice.query(p, [0.0] * (3 * (QCAP + 1))))
for name, pts, pat in [("no point", [], "at least one"), ("4 numbers", [0, 0, 0, 0], "3 per point"),
                       ("NaN", [0, float("nan"), 0], "NaN"), ("-Inf", [0, 0, -float("inf")], "NaN or inf")]:
    expect(Q, name, C.INVALID_ARGUMENT, pat, lambda: alice.query(p, pts))
qc, _ = call(lambda: alice.query(p, [1e300, -1e300, 1e300], frames=True))
record(Q, "point at ±1e300 (far outside)", "OK, clamped to the box", qc == C.OK, qc.name)


def raw_query(sid, n_points):
    """A QueryMetricRequest of n_points zeros, serialized by hand (no Python float list)."""
    body = b"\0" * (24 * n_points)
    msg = b"\x0a" + varint(len(sid)) + sid.encode() + b"\x12" + varint(len(body)) + body
    f = raw_channel.unary_unary("/acsmesh.v1.Remesher/QueryMetric", request_serializer=None,
                                response_deserializer=pb.QueryMetricResponse.FromString)
    return f(msg, metadata=md(token_a, sid), timeout=120)


hwm0 = vm("VmHWM")
# gRPC checks its receive limit only once the whole message is in; --transport-memory (gRPC's
# memory quota) stops it at TRANSPORT bytes by resetting the stream (ENHANCE_YOUR_CALM, error
# code 11, RESOURCE_EXHAUSTED). Without the quota it held all 229 MiB; a handler that allocated
# the points would add > 700.
code, msg = expect(Q, "10^7 points in one call (240 MB message)", C.RESOURCE_EXHAUSTED,
                   "larger than max|error code 11", lambda: raw_query(p, 10_000_000))
record(Q, "  ... server memory while refusing it (gRPC's receive buffer)",
       f"VmHWM +< --transport-memory + 32 MiB = {(TRANSPORT >> 20) + 32} MiB",
       vm("VmHWM") - hwm0 < TRANSPORT + (32 << 20), f"+{(vm('VmHWM') - hwm0) >> 20} MiB")
code, msg = expect(Q, f"{QCAP * 4} points (under the message cap, over the point cap)",
                   C.RESOURCE_EXHAUSTED, "max-query-points", lambda: raw_query(p, QCAP * 4))

# -- session ids -------------------------------------------------------------------------------
I = "session ids"
SESSION_CALLS = {
    "GetSession": lambda c, s: c.stub.GetSession(pb.GetSessionRequest(session_id=s),
                                                 metadata=c._md(s), timeout=30),
    "CloseSession": lambda c, s: c.close_session(s),
    "UploadMesh": lambda c, s: c.upload(s, cylinder),
    "SetParameters": lambda c, s: c.stub.SetParameters(pb.SetParametersRequest(
        session_id=s, update_mask={"paths": ["gradation"]}), metadata=c._md(s), timeout=30),
    "BuildControlSpace": lambda c, s: c.build_control_space(s),
    "AddMetricSources": lambda c, s: c.add_sources(s, ctr, tensors=[0.1, 0, 0, 0.1, 0, 0.1]),
    "QueryMetric": lambda c, s: c.query(s, ctr),
    "Remesh": lambda c, s: list(c.remesh(s)),
    "DownloadMesh": lambda c, s: c.download(s),
    "ExportControlSpace": lambda c, s: list(c.stub.ExportControlSpace(
        pb.ExportControlSpaceRequest(session_id=s), metadata=c._md(s), timeout=30)),
}
for kind, sid in [("random 32 hex digits", "%032x" % rng.getrandbits(128)),
                  ("another token's (alice's reference, as bob)", ref_a),
                  ("random printable junk", "".join(chr(rng.randrange(33, 127)) for _ in range(40)))]:
    bad = []
    for rpc, f in SESSION_CALLS.items():
        code, msg = call(lambda: f(bob, sid))
        if code != C.NOT_FOUND or "not found" not in msg:
            bad.append(f"{rpc}: {code.name}")
    record(I, f"{kind}, on all {len(SESSION_CALLS)} session RPCs", "NOT_FOUND ~ /not found/", not bad,
           ", ".join(bad) or "NOT_FOUND on all")
code, msg = expect(I, "a 1 MB session id", C.NOT_FOUND, "not found",
                   lambda: bob.stub.GetSession(pb.GetSessionRequest(session_id="f" * 1000000),
                                               timeout=30, metadata=bob._md()))
record(I, "  ... the id's echo in the message is bounded", "< 1000 chars", len(msg) < 1000,
       f"{len(msg)} chars")
expect(I, "empty session id", C.INVALID_ARGUMENT, "session_id is empty",
       lambda: bob.stub.GetSession(pb.GetSessionRequest(session_id=""), metadata=bob._md()))
expect(I, "x-session-id differs from session_id", C.INVALID_ARGUMENT, "x-session-id",
       lambda: alice.stub.GetSession(pb.GetSessionRequest(session_id=ref_a),
                                     metadata=md(token_a, victim)))
bad_utf8 = b"\x0a\x04\xff\xfe\xfd\xfc"
code, msg = call(lambda: raw_channel.unary_unary(
    "/acsmesh.v1.Remesher/GetSession", request_serializer=None,
    response_deserializer=pb.Session.FromString)(bad_utf8, metadata=md(token_a), timeout=30))
record(I, "session id that is not UTF-8 (hand-serialized)",
       "a refusal by gRPC's parser (INTERNAL/INVALID_ARGUMENT), server up",
       code in (C.INTERNAL, C.INVALID_ARGUMENT, C.NOT_FOUND) and alive(), f"{code.name}: {msg[:80]}")
# Expired: a server whose TTL is 1 s.
ex = acsmesh_client.Client(expiry_addr, deadline=30.0)
es = ex.create_session().id
ex.upload(es, cylinder)
time.sleep(2.5)
bad = []
for rpc, f in SESSION_CALLS.items():
    code, msg = call(lambda: f(ex, es))
    if code != C.NOT_FOUND:
        bad.append(f"{rpc}: {code.name}")
record(I, "expired (idle past --session-ttl 1), on all session RPCs", "NOT_FOUND", not bad,
       ", ".join(bad) or "NOT_FOUND on all")
expect(I, "session id with a newline and a forged log line (text log)", C.NOT_FOUND, "not found",
       lambda: ex.stub.GetSession(pb.GetSessionRequest(
           session_id="0\nFORGED-LINE call method=CloseSession status=OK"), timeout=30))
lst = ex.stub.ListSessions(pb.ListSessionsRequest(), timeout=30)
record(I, "  ... expired session no longer listed", "absent", es not in [x.id for x in lst.sessions],
       f"{len(lst.sessions)} listed")

# -- after: the failed uploads kept the victim's mesh; reference sessions unchanged ------------
A = "isolation"
record(A, "victim session keeps its mesh through every failed upload", "same CRC-32",
       crc(alice.download(victim, fmt=pb.MESH_FORMAT_OBJ)) == victim_mesh,
       f"{crc(alice.download(victim, fmt=pb.MESH_FORMAT_OBJ)):08x} vs {victim_mesh:08x}")
after = (fingerprint(alice, ref_a), fingerprint(bob, ref_b))
record(A, "reference sessions of both tokens: input, result, field, query, versions", "identical",
       after == before, "identical" if after == before else f"{before} != {after}")
hwm = vm("VmHWM")
# Sessions hold at most the budget, gRPC's buffers (refused messages included, overlapping or
# not) at most --transport-memory; 64 MiB of slack for engine transients charged after their
# stage and the allocator. Anything unbounded (a declared 1e8 vertices) is GBs.
record(A, "server peak memory (VmHWM)", "< start RSS + budget + transport memory + 64 MiB",
       hwm < rss_start + BUDGET + TRANSPORT + (64 << 20),
       f"VmHWM {hwm >> 20} MiB, start RSS {rss_start >> 20} MiB, budget {BUDGET >> 20} MiB, "
       f"transport memory {TRANSPORT >> 20} MiB")
record(A, "server alive after every case", "alive", alive(), "alive" if alive() else "dead")

with open(rows_file, "w") as out:
    for group, name, expected, got, ok in results:
        got = got.replace("|", "\\|").replace("\n", " ")
        expected = expected.replace("|", "\\|")
        out.write(f"| {group} | {name} | {expected} | {'pass' if ok else 'FAIL'}: {got} |\n")
print(f"hostile: {len(results)} cases, {len(results) - failures} passed, {failures} failed; "
      f"{tried} random blobs; VmHWM {vm('VmHWM') >> 20} MiB", flush=True)
sys.exit(1 if failures else 0)
