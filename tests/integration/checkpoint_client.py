"""Drives one session for the checkpoint tests (service_checkpoint*_test.sh) with the Python
client and prints what must survive a restart as JSON, so the scripts can compare before/after.

Usage: checkpoint_client.py ADDR TOKEN CMD ID|MESH [DEADLINE]   (TOKEN "-" = none)
  ACSMESH_RETRY_NOT_FOUND=0 in the environment turns the client's NOT_FOUND retry off;
  ACSMESH_MAX_ATTEMPTS=1 its UNAVAILABLE retry of idempotent calls.
  setup MESH  create, upload, build, add a source, remesh; prints the session id
  empty       create a session with parameters only; prints its id
  snapshot ID versions, parameters, metric at fixed points, control-space and result digests
  add ID      adds one finer source at the origin (AddMetricSources)
  remesh ID   remeshes and prints the digest of the result (Draco bytes as sent)
  get ID      GetSession, or the gRPC status code name on error
"""
import hashlib
import json
import os
import sys

import grpc

import acsmesh_client
from acsmesh_client import pb

addr, token, cmd = sys.argv[1:4]
arg = sys.argv[4] if len(sys.argv) > 4 else ""
deadline = float(sys.argv[5]) if len(sys.argv) > 5 else 300.0
c = acsmesh_client.Client(addr, token=None if token == "-" else token, deadline=deadline,
                          retry_not_found=os.environ.get("ACSMESH_RETRY_NOT_FOUND", "1") != "0",
                          max_attempts=int(os.environ.get("ACSMESH_MAX_ATTEMPTS", "4")))
POINTS = [x * 0.05 for x in range(-9, 10)]
POINTS = [v for i in range(len(POINTS)) for v in (POINTS[i], POINTS[-1 - i], 0.3 * POINTS[i])]


def source(scale):
    h = scale
    return dict(points=[0.0, 0.0, 0.0], tensors=[h, 0, 0, h, 0, h])


def remesh(sid):
    chunks, report = b"", None
    for e in c.remesh(sid):
        if e.HasField("mesh_chunk"):
            chunks += e.mesh_chunk.data
        if e.HasField("report"):
            report = e.report
    return {"result_sha": hashlib.sha256(chunks).hexdigest(), "vertices": report.vertices,
            "faces": report.faces}


def export_acs(sid):
    req = pb.ExportControlSpaceRequest(session_id=sid)
    data = b"".join(ch.data for ch in c.stub.ExportControlSpace(
        req, metadata=c._md(sid), timeout=deadline))
    return hashlib.sha256(data).hexdigest()


try:
    if cmd == "setup":
        s = c.create_session(gradation=1.8)
        c.upload(s.id, open(arg, "rb").read())
        c.build_control_space(s.id)
        h = c.query(s.id, [0.0, 0.0, 0.0], frames=True).sizes[0]
        c.add_sources(s.id, **source(h / 3))
        remesh(s.id)
        print(s.id)
    elif cmd == "empty":
        print(c.create_session(gradation=1.6, h_max_relative=0.05).id)
    elif cmd == "snapshot":
        g = c.get_session(arg)
        out = {"mesh_version": g.mesh_version, "control_space_version": g.control_space_version,
               "result_version": g.result_version, "has_mesh": g.has_mesh,
               "stale": g.control_space_stale, "gradation": g.parameters.gradation,
               "faces": g.mesh_faces, "created": g.created.seconds}
        if g.has_control_space:
            out["query"] = list(c.query(arg, POINTS).tensors)
            out["acs_sha"] = export_acs(arg)
        if g.has_result:
            data = c.download(arg, which=pb.MESH_KIND_RESULT)
            out["download_sha"] = hashlib.sha256(data).hexdigest()
        print(json.dumps(out, sort_keys=True))
    elif cmd == "add":
        h = c.query(arg, [0.0, 0.0, 0.0], frames=True).sizes[0]
        print(c.add_sources(arg, **source(h / 2)).control_space_version)
    elif cmd == "remesh":
        print(json.dumps(remesh(arg), sort_keys=True))
    elif cmd == "get":
        print(c.get_session(arg).id)
    else:
        sys.exit("unknown command " + cmd)
except grpc.RpcError as e:
    print(e.code().name, e.details(), file=sys.stderr)
    print(e.code().name)
    sys.exit(1)
