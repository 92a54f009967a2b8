"""Load and check for service_state_faults_test.sh (kill -9 during load with --state-dir).

Usage: state_faults_client.py ADDR CMD FILE [MESH]
  setup FILE MESH  makes 3 sessions with a control space ("acs": AddMetricSources bumps
                   control_space_version) and 3 without a mesh ("par": SetParameters changes
                   gradation); writes their ids and kinds to FILE as JSON
  load FILE        loops over them until a call fails, appending to FILE.log one line before
                   each call ("try ID VALUE") and one after its OK ("ack ID VALUE"), flushed
  check FILE       after the restart: every session loads, its state is the last acknowledged
                   value or the one in flight (never older, never anything else); prints a line
                   per session and exits 1 on a violation
"""
import json
import random
import sys

import grpc
from google.protobuf import field_mask_pb2

import acsmesh_client
from acsmesh_client import pb

addr, cmd, path = sys.argv[1:4]
c = acsmesh_client.Client(addr, deadline=60.0)


def state(sid, kind):
    g = c.get_session(sid)
    return g.control_space_version if kind == "acs" else round(g.parameters.gradation, 6)


if cmd == "setup":
    first_vertex = next(l for l in open(sys.argv[4]) if l.startswith("v "))
    point = [float(x) for x in first_vertex.split()[1:4]]
    sessions = []
    for _ in range(3):
        s = c.create_session()
        c.upload(s.id, open(sys.argv[4], "rb").read())
        c.build_control_space(s.id)
        sessions.append({"id": s.id, "kind": "acs"})
    for _ in range(3):
        sessions.append({"id": c.create_session(gradation=1.5).id, "kind": "par"})
    json.dump({"point": point, "sessions": sessions}, open(path, "w"))
elif cmd == "load":
    cfg = json.load(open(path))
    log = open(path + ".log", "a", buffering=1)
    for s in cfg["sessions"]:
        log.write(f"ack {s['id']} {state(s['id'], s['kind'])}\n")
    step = 0
    try:
        while True:
            step += 1
            s = random.choice(cfg["sessions"])
            if s["kind"] == "acs":
                value = state(s["id"], "acs") + 1
                log.write(f"try {s['id']} {value}\n")
                h = 0.02 + 0.01 * (step % 7)
                r = c.add_sources(s["id"], points=cfg["point"], tensors=[h, 0, 0, h, 0, h])
                got = r.control_space_version
            else:
                value = round(1.2 + 0.005 * (step % 300), 6)
                log.write(f"try {s['id']} {value}\n")
                req = pb.SetParametersRequest(
                    session_id=s["id"], parameters=pb.SessionParameters(gradation=value),
                    update_mask=field_mask_pb2.FieldMask(paths=["gradation"]))
                c.stub.SetParameters(req, metadata=c._md(s["id"]), timeout=60)
                got = value
            log.write(f"ack {s['id']} {got}\n")
    except grpc.RpcError as e:
        print(f"load stopped after {step} calls: {e.code().name}", flush=True)
elif cmd == "check":
    cfg = json.load(open(path))
    acked, tried = {}, {}
    for line in open(path + ".log"):
        parts = line.split()
        if len(parts) != 3:
            continue  # a line cut by the kill
        what, sid, value = parts
        (acked if what == "ack" else tried)[sid] = float(value)
        if what == "ack":
            tried.pop(sid, None)
    bad = 0
    for s in cfg["sessions"]:
        sid = s["id"]
        now = float(state(sid, s["kind"]))
        ok = now == acked[sid] or (sid in tried and now == tried[sid])
        print(f"{s['kind']} {sid}: restored {now}, last acknowledged {acked[sid]}, "
              f"in flight {tried.get(sid)}: {'ok' if ok else 'LOST OR WRONG'}")
        bad += not ok
        if s["kind"] == "acs":
            c.query(sid, cfg["point"])  # the restored control space answers
    print(f"{sum(1 for l in open(path + '.log') if l.startswith('ack'))} acknowledged changes")
    sys.exit(1 if bad else 0)
else:
    sys.exit("unknown command " + cmd)
