"""How much memory the server spends on a message gRPC refuses, and what uploads cost.

Usage: grpc_buffer_probe.py ADDR SERVER_PID CASE [ARG]
  query N       one QueryMetric of N zero points (24 N bytes), serialized by hand
  chunk MIB     one UploadMesh message carrying MIB MiB
  transfer MIB  MIB MiB in 64 kB messages with a wrong CRC-32: the server takes every byte and
                answers DATA_LOSS without decoding (pure transfer; needs --max-upload-bytes and
                --memory-budget above MIB MiB)
  upload FILE   FILE through the Python client (64 kB messages, decode + preprocessing)
  parallel NxMIB[+query]  N transfers of MIB MiB on N connections, with +query one 10^7-point
                QueryMetric beside them; prints the status of every call
Prints one line: case, status, seconds, and the server's VmHWM/VmRSS before and after (MiB).
Run by grpc_buffer_probe.sh, which starts a fresh server for every case.
"""
import sys
import time
import zlib

import grpc

import acsmesh_client
from acsmesh_client import pb

addr, pid, case = sys.argv[1], int(sys.argv[2]), sys.argv[3]
arg = sys.argv[4] if len(sys.argv) > 4 else ""


def vm(field):
    for line in open(f"/proc/{pid}/status"):
        if line.startswith(field + ":"):
            return int(line.split()[1]) * 1024
    return 0


def varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


channel = grpc.insecure_channel(addr, options=[("grpc.max_send_message_length", -1),
                                               ("grpc.max_receive_message_length", -1)])
client = acsmesh_client.Client(addr, deadline=300.0)
stub = acsmesh_client.pb_grpc.RemesherStub(channel)


def header(sid, size, crc):
    return pb.UploadHeader(session_id=sid, total_size=size, crc32=crc)


def run():
    if case == "query":
        n = int(arg)
        body = b"\0" * (24 * n)
        sid = "probe"
        msg = b"\x0a" + varint(len(sid)) + sid.encode() + b"\x12" + varint(len(body)) + body
        f = channel.unary_unary("/acsmesh.v1.Remesher/QueryMetric", request_serializer=None,
                                response_deserializer=pb.QueryMetricResponse.FromString)
        return lambda: f(msg, metadata=[("x-session-id", sid)], timeout=300)
    sid = client.create_session().id
    if case == "chunk":
        data = b"\0" * (int(arg) << 20)
        reqs = [pb.UploadMeshRequest(header=header(sid, len(data), zlib.crc32(data)), data=data)]
        return lambda: stub.UploadMesh(iter(reqs), metadata=[("x-session-id", sid)], timeout=300)
    if case == "transfer":
        size = int(arg) << 20
        piece = b"\x5a" * 65536

        def reqs():
            yield pb.UploadMeshRequest(header=header(sid, size, 1), data=piece)
            for _ in range(1, size // len(piece)):
                yield pb.UploadMeshRequest(data=piece)
        return lambda: stub.UploadMesh(reqs(), metadata=[("x-session-id", sid)], timeout=300)
    if case == "parallel":
        # N legit 64 kB-message transfers of MIB MiB, each on its own connection, and with
        # "+query" one 10^7-point QueryMetric sent beside them: which calls survive?
        n, mib = (int(x) for x in arg.split("+")[0].split("x"))
        with_query = arg.endswith("+query")
        size = mib << 20
        piece = b"\x5a" * 65536
        results = []

        def one(i):
            ch = grpc.insecure_channel(addr, options=[("grpc.use_local_subchannel_pool", 1)])
            st = acsmesh_client.pb_grpc.RemesherStub(ch)
            c = acsmesh_client.Client(addr)
            s = c.create_session().id

            def reqs():
                yield pb.UploadMeshRequest(header=header(s, size, 1), data=piece)
                for _ in range(1, size // len(piece)):
                    yield pb.UploadMeshRequest(data=piece)
            try:
                st.UploadMesh(reqs(), metadata=[("x-session-id", s)], timeout=300)
                results.append("OK")
            except grpc.RpcError as e:
                results.append(e.code().name if e.code() != grpc.StatusCode.DATA_LOSS
                               else "DATA_LOSS(ok)")

        def go():
            import threading
            ts = [threading.Thread(target=one, args=(i,)) for i in range(n)]
            for t in ts:
                t.start()
            if with_query:
                body = b"\0" * 240_000_000
                msg = b"\x0a\x05probe\x12" + varint(len(body)) + body
                f = channel.unary_unary("/acsmesh.v1.Remesher/QueryMetric",
                                        request_serializer=None,
                                        response_deserializer=pb.QueryMetricResponse.FromString)
                try:
                    f(msg, timeout=300)
                except grpc.RpcError as e:
                    results.append("query " + e.code().name)
            for t in ts:
                t.join()
            print("parallel results:", sorted(results))
        return go
    if case == "upload":
        data = open(arg, "rb").read()
        return lambda: client.upload(sid, data)
    raise SystemExit(f"unknown case {case}")


fn = run()
hwm0, rss0 = vm("VmHWM"), vm("VmRSS")
t0 = time.monotonic()
try:
    fn()
    code, details = "OK", ""
except grpc.RpcError as e:
    code, details = e.code().name, (e.details() or "")[:80]
dt = time.monotonic() - t0
hwm1, rss1 = vm("VmHWM"), vm("VmRSS")
print(f"{case} {arg}: {code} {details!r} {dt:.3f} s; VmHWM {hwm0 >> 20} -> {hwm1 >> 20} MiB "
      f"(+{(hwm1 - hwm0) >> 20}), VmRSS {rss0 >> 20} -> {rss1 >> 20} MiB", flush=True)
