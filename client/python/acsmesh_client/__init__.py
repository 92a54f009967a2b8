"""Python client of the acsmesh.v1.Remesher service (docs/service.md).

The protocol modules (acsmesh.v1.remesher_pb2, *_pb2_grpc) are generated from proto/ at build
time into build/python; put that folder and client/python on PYTHONPATH.
"""
import random
import secrets
import time
import zlib

import grpc

from acsmesh.v1 import remesher_pb2 as pb
from acsmesh.v1 import remesher_pb2_grpc as pb_grpc

CHUNK = 64 * 1024  # bytes per upload message (the server allows up to 1 MiB)


class Client:
    """One channel to a server; every session call sends x-session-id and the bearer token.

    CreateSession proposes the new id in x-session-id so that a proxy hashing on it (nginx
    `hash $http_x_session_id consistent`, Envoy ring hash) routes the create like the session's
    later calls. Session calls that get NOT_FOUND are tried once more after retry_delay seconds:
    after a failover the session's new replica loads it from the shared state directory
    (docs/deployment.md). NOT_FOUND means the call did nothing, so repeating it is safe.
    Idempotent calls (GetSession, QueryMetric, DownloadMesh) are also tried up to
    max_attempts times while they get UNAVAILABLE, with exponential backoff from retry_delay, as
    the C++ client does: behind nginx the first call routed to a replica that just died is
    answered 502 (UNAVAILABLE) by nginx itself, and the next one goes to a live replica.
    """

    def __init__(self, target, token=None, deadline=120.0, retry_not_found=True,
                 retry_delay=0.1, max_attempts=4):
        self.channel = grpc.insecure_channel(target)
        self.stub = pb_grpc.RemesherStub(self.channel)
        self.token = token
        self.deadline = deadline
        self.retry_not_found = retry_not_found
        self.retry_delay = retry_delay
        self.max_attempts = max_attempts

    def _again_if_not_found(self, session_id, attempt):
        """attempt() once, and once more if it fails with NOT_FOUND."""
        try:
            return attempt()
        except grpc.RpcError as e:
            if not self.retry_not_found or e.code() != grpc.StatusCode.NOT_FOUND:
                raise
        time.sleep(self.retry_delay)
        return attempt()

    def _idempotent(self, session_id, attempt):
        """_again_if_not_found(attempt), tried again while it fails with UNAVAILABLE."""
        backoff = self.retry_delay
        for n in range(1, self.max_attempts + 1):
            try:
                return self._again_if_not_found(session_id, attempt)
            except grpc.RpcError as e:
                if e.code() != grpc.StatusCode.UNAVAILABLE or n >= self.max_attempts:
                    raise
            time.sleep(backoff * random.uniform(0.5, 1.5))
            backoff *= 2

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
        return self.stub.CreateSession(req, metadata=self._md(secrets.token_hex(16)),
                                       timeout=self.deadline)

    def get_session(self, session_id):
        req = pb.GetSessionRequest(session_id=session_id)
        return self._idempotent(session_id, lambda: self.stub.GetSession(
            req, metadata=self._md(session_id), timeout=self.deadline))

    def upload(self, session_id, data, fmt=pb.MESH_FORMAT_UNSPECIFIED, chunk=CHUNK):
        """Uploads mesh bytes in chunks with their CRC-32; returns the mesh summary reply."""
        def messages():
            header = pb.UploadHeader(session_id=session_id, format=fmt, total_size=len(data),
                                     crc32=zlib.crc32(data) & 0xFFFFFFFF)
            for i in range(0, len(data), chunk):
                yield pb.UploadMeshRequest(header=header if i == 0 else None,
                                           data=data[i:i + chunk])
        return self._again_if_not_found(session_id, lambda: self.stub.UploadMesh(
            messages(), metadata=self._md(session_id), timeout=self.deadline))

    def build_control_space(self, session_id, method=pb.BUILD_METHOD_UNSPECIFIED):
        req = pb.BuildControlSpaceRequest(session_id=session_id, method=method)
        return self._again_if_not_found(session_id, lambda: self.stub.BuildControlSpace(
            req, metadata=self._md(session_id), timeout=self.deadline))

    def add_sources(self, session_id, points, tensors=None, sizes=None, directions=None):
        """points: flat x,y,z list; tensors: 6 per point (T upper triangle) or sizes+directions."""
        src = pb.MetricSources(points=points, tensors=tensors or [], sizes=sizes or [],
                               directions=directions or [])
        req = pb.AddMetricSourcesRequest(session_id=session_id, sources=src)
        return self._again_if_not_found(session_id, lambda: self.stub.AddMetricSources(
            req, metadata=self._md(session_id), timeout=self.deadline))

    def query(self, session_id, points, frames=False, batch=65536):
        """points: flat x,y,z list (or array). Sent `batch` points a call, since the server
        takes at most --max-query-points in one; the replies are joined in order into one
        QueryMetricResponse. An empty or ragged list still goes out once, for the server's error."""
        n, ragged = len(points) // 3, len(points) % 3 != 0
        step = max(1, int(batch))
        out = pb.QueryMetricResponse()
        begin = 0
        while True:
            end = n if ragged else min(n, begin + step)
            req = pb.QueryMetricRequest(session_id=session_id, include_frames=frames,
                                        points=points[3 * begin:len(points) if ragged else 3 * end])
            r = self._idempotent(session_id, lambda: self.stub.QueryMetric(
                req, metadata=self._md(session_id), timeout=self.deadline))
            out.tensors.extend(r.tensors)
            out.sizes.extend(r.sizes)
            out.directions.extend(r.directions)
            out.control_space_version = r.control_space_version
            begin = end
            if begin >= n:
                return out

    def remesh(self, session_id, **options):
        """Yields RemeshEvents (progress, mesh chunks, quality report)."""
        req = pb.RemeshRequest(session_id=session_id, options=pb.RemeshOptions(**options))

        def events():  # NOT_FOUND comes before any event, so the retry repeats nothing
            stream = self.stub.Remesh(req, metadata=self._md(session_id), timeout=self.deadline)
            return stream, next(stream, None)
        stream, first = self._again_if_not_found(session_id, events)
        if first is not None:
            yield first
            yield from stream

    def download(self, session_id, which=pb.MESH_KIND_INPUT, fmt=pb.MESH_FORMAT_DRACO):
        """The mesh bytes, size and CRC-32 checked."""
        req = pb.DownloadMeshRequest(session_id=session_id, which=which, format=fmt)
        data, total, crc = b"", 0, 0
        chunks = self._idempotent(session_id, lambda: list(self.stub.DownloadMesh(
            req, metadata=self._md(session_id), timeout=self.deadline)))
        for c in chunks:
            if c.offset == 0:
                total, crc = c.total_size, c.crc32
            data += c.data
        if len(data) != total or (zlib.crc32(data) & 0xFFFFFFFF) != crc:
            raise IOError("download size or CRC-32 mismatch")
        return data

    def close_session(self, session_id):
        req = pb.CloseSessionRequest(session_id=session_id)
        return self._again_if_not_found(session_id, lambda: self.stub.CloseSession(
            req, metadata=self._md(session_id), timeout=self.deadline))
