"""Python client of the acsmesh.v1.Remesher service (docs/service.md).

The protocol modules (acsmesh.v1.remesher_pb2, *_pb2_grpc) are generated from proto/ at build
time into build/python; put that folder and client/python on PYTHONPATH.
"""
import zlib

import grpc

from acsmesh.v1 import remesher_pb2 as pb
from acsmesh.v1 import remesher_pb2_grpc as pb_grpc

CHUNK = 64 * 1024  # bytes per upload message (the server allows up to 1 MiB)


class Client:
    """One channel to a server; every session call sends x-session-id and the bearer token."""

    def __init__(self, target, token=None, deadline=120.0):
        self.channel = grpc.insecure_channel(target)
        self.stub = pb_grpc.RemesherStub(self.channel)
        self.token = token
        self.deadline = deadline

    def _md(self, session_id=None):
        md = []
        if self.token:
            md.append(("authorization", "Bearer " + self.token))
        if session_id:
            md.append(("x-session-id", session_id))
        return md

    def create_session(self, **parameters):
        """Creates a session; keyword arguments are SessionParameters fields."""
        req = pb.CreateSessionRequest(parameters=pb.SessionParameters(**parameters))
        return self.stub.CreateSession(req, metadata=self._md(), timeout=self.deadline)

    def upload(self, session_id, data, fmt=pb.MESH_FORMAT_UNSPECIFIED, chunk=CHUNK):
        """Uploads mesh bytes in chunks with their CRC-32; returns the mesh summary reply."""
        def messages():
            header = pb.UploadHeader(session_id=session_id, format=fmt, total_size=len(data),
                                     crc32=zlib.crc32(data) & 0xFFFFFFFF)
            for i in range(0, len(data), chunk):
                yield pb.UploadMeshRequest(header=header if i == 0 else None,
                                           data=data[i:i + chunk])
        return self.stub.UploadMesh(messages(), metadata=self._md(session_id),
                                    timeout=self.deadline)

    def build_control_space(self, session_id, method=pb.BUILD_METHOD_UNSPECIFIED):
        req = pb.BuildControlSpaceRequest(session_id=session_id, method=method)
        return self.stub.BuildControlSpace(req, metadata=self._md(session_id),
                                           timeout=self.deadline)

    def add_sources(self, session_id, points, tensors=None, sizes=None, directions=None):
        """points: flat x,y,z list; tensors: 6 per point (T upper triangle) or sizes+directions."""
        src = pb.MetricSources(points=points, tensors=tensors or [], sizes=sizes or [],
                               directions=directions or [])
        req = pb.AddMetricSourcesRequest(session_id=session_id, sources=src)
        return self.stub.AddMetricSources(req, metadata=self._md(session_id),
                                          timeout=self.deadline)

    def query(self, session_id, points, frames=False):
        req = pb.QueryMetricRequest(session_id=session_id, points=points, include_frames=frames)
        return self.stub.QueryMetric(req, metadata=self._md(session_id), timeout=self.deadline)

    def remesh(self, session_id, **options):
        """Yields RemeshEvents (progress, mesh chunks, quality report)."""
        req = pb.RemeshRequest(session_id=session_id, options=pb.RemeshOptions(**options))
        return self.stub.Remesh(req, metadata=self._md(session_id), timeout=self.deadline)

    def download(self, session_id, which=pb.MESH_KIND_INPUT, fmt=pb.MESH_FORMAT_DRACO):
        """The mesh bytes, size and CRC-32 checked."""
        req = pb.DownloadMeshRequest(session_id=session_id, which=which, format=fmt)
        data, total, crc = b"", 0, 0
        for c in self.stub.DownloadMesh(req, metadata=self._md(session_id),
                                        timeout=self.deadline):
            if c.offset == 0:
                total, crc = c.total_size, c.crc32
            data += c.data
        if len(data) != total or (zlib.crc32(data) & 0xFFFFFFFF) != crc:
            raise IOError("download size or CRC-32 mismatch")
        return data

    def close_session(self, session_id):
        req = pb.CloseSessionRequest(session_id=session_id)
        return self.stub.CloseSession(req, metadata=self._md(session_id), timeout=self.deadline)
