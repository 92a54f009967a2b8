"""The simulation use case: upload a mesh, build its control space, add finer sources where an
error estimate is high, (remesh,) and query the metric there. Remesh is pending on the server
(UNIMPLEMENTED); the example reports that and goes on.

Usage: PYTHONPATH=build/python:client/python python3 simulation_loop.py HOST:PORT MESH
"""
import sys

import grpc

import acsmesh_client
from acsmesh_client import pb

target, mesh = sys.argv[1], sys.argv[2]
c = acsmesh_client.Client(target)
s = c.create_session(gradation=2.0)
summary = c.upload(s.id, open(mesh, "rb").read()).summary
print(f"uploaded: {summary.vertices} vertices, {summary.faces} faces")
c.build_control_space(s.id)


def remesh():
    try:
        for event in c.remesh(s.id):
            if event.HasField("report"):
                print("remeshed:", event.report.faces, "faces")
    except grpc.RpcError as e:
        print("remesh:", e.code().name, "-", e.details())


remesh()
# A stand-in error estimate: high near the bounding-box centre.
centre = [(a + b) / 2 for a, b in zip(summary.bbox_min, summary.bbox_max)]
before = c.query(s.id, centre, frames=True)
h = before.sizes[0] / 4
r = c.add_sources(s.id, centre, tensors=[h, 0, 0, h, 0, h])
print(f"added a source of size {h:.4g}: {r.nodes_changed} nodes changed")
remesh()
after = c.query(s.id, centre, frames=True)
print(f"size at the centre: {before.sizes[0]:.4g} -> {after.sizes[0]:.4g}")
c.close_session(s.id)
