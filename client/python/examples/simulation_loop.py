"""The simulation use case: upload a mesh, build its control space, remesh, add finer sources
where an error estimate is high, remesh again and query the metric there.

Usage: PYTHONPATH=build/python:client/python python3 simulation_loop.py HOST:PORT MESH
Prints the result sizes and how many vertices lie near the refined spot before and after.
"""
import math
import sys

import acsmesh_client
from acsmesh_client import pb

target, mesh = sys.argv[1], sys.argv[2]
c = acsmesh_client.Client(target, deadline=600.0)
s = c.create_session(gradation=2.0)
summary = c.upload(s.id, open(mesh, "rb").read()).summary
print(f"uploaded: {summary.vertices} vertices, {summary.faces} faces")
c.build_control_space(s.id)


def remesh():
    """Remeshes and returns the result's vertices (downloaded as OBJ)."""
    for event in c.remesh(s.id):
        if event.HasField("report"):
            print(f"remeshed: {event.report.vertices} vertices, {event.report.faces} faces")
    obj = c.download(s.id, which=pb.MESH_KIND_RESULT, fmt=pb.MESH_FORMAT_OBJ).decode()
    return [tuple(map(float, l.split()[1:4])) for l in obj.splitlines() if l.startswith("v ")]


first = remesh()
# A stand-in error estimate: high around the result vertex nearest the bounding-box centre.
centre = [(a + b) / 2 for a, b in zip(summary.bbox_min, summary.bbox_max)]
spot = min(first, key=lambda p: math.dist(p, centre))
diagonal = math.dist(summary.bbox_min, summary.bbox_max)
radius = 0.1 * diagonal
hot = [p for p in first if math.dist(p, spot) < radius]
before = c.query(s.id, list(spot), frames=True)
h = min(before.sizes[0:3]) / 3
points = [x for p in hot for x in p]
r = c.add_sources(s.id, points, tensors=[h, 0, 0, h, 0, h] * len(hot))
print(f"added {len(hot)} sources of size {h:.4g}: {r.nodes_changed} nodes changed")
second = remesh()
after = c.query(s.id, list(spot), frames=True)
print(f"size at the spot: {min(before.sizes[0:3]):.4g} -> {max(after.sizes[0:3]):.4g} (asked {h:.4g})")
near = lambda vs: sum(1 for p in vs if math.dist(p, spot) < radius)
far = lambda vs: sum(1 for p in vs if math.dist(p, spot) > 3 * radius)
print(f"vertices near the spot: {near(first)} -> {near(second)}")
print(f"vertices far from the spot: {far(first)} -> {far(second)}")
c.close_session(s.id)
