# syntax=docker/dockerfile:1
# acsmesh-server image: docker build -f docker/Dockerfile -t acsmesh:dev .   (context = repo root)
# Build stage: the project's own scripts (scripts/setup.sh packages, scripts/build.sh), so the
# image builds exactly as CI does. Runtime stage: Debian's runtime libraries only, non-root.
# How this file was checked without a Docker engine: docs/deployment.md.

FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/setup.sh scripts/setup.sh
# ACSMESH_SETUP=build: the build packages only (no test tools such as nginx or kubectl).
RUN ACSMESH_SETUP=build bash scripts/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN ACSMESH_JOBS=4 bash scripts/build.sh /src/build -DACSMESH_BUILD_SERVER=ON \
      -DACSMESH_BUILD_TESTS=OFF -DACSMESH_BUILD_BENCH=OFF \
 && strip --strip-unneeded build/bin/acsmesh-server build/bin/acsmesh

FROM debian:bookworm-slim AS runtime
# The shared libraries acsmesh-server and acsmesh link (readelf NEEDED -> Debian package;
# tests/integration/docker_image_test.sh checks this list against the built binaries).
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libc6 libgcc-s1 libstdc++6 zlib1g libssl3 \
      libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 \
      libdraco7 libopenmesh1 libtbb12 libspdlog1.10 libfmt9 libpng16-16 \
 && rm -rf /var/lib/apt/lists/*
RUN useradd --system --uid 10001 --user-group --home-dir /var/lib/acsmesh --no-create-home acsmesh \
 && mkdir -p /var/lib/acsmesh && chown acsmesh:acsmesh /var/lib/acsmesh
COPY --from=build /src/build/bin/acsmesh-server /src/build/bin/acsmesh /usr/local/bin/

# Every flag also reads ACSMESH_<NAME> (docs/service.md); these are the container defaults.
ENV ACSMESH_LISTEN=0.0.0.0:50051 \
    ACSMESH_STATE_DIR=/var/lib/acsmesh \
    ACSMESH_LOG_FORMAT=json
# glibc's malloc asks for transparent huge pages on its large blocks: a remesh fills hundreds of
# MB of fresh arrays, and 4 KiB page faults were ~11 % of bunny_loop2's time (docs/benchmarks.md).
ENV GLIBC_TUNABLES=glibc.malloc.hugetlb=1
# Session checkpoints (--state-dir): a volume, shared between replicas (docs/deployment.md).
VOLUME ["/var/lib/acsmesh"]
EXPOSE 50051
USER 10001:10001
# grpc.health.v1 Check of the Remesher service through the bundled CLI: exit 0 only if SERVING
# (NOT_SERVING while draining exits 4).
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 \
  CMD ["acsmesh", "health", "--server", "127.0.0.1:50051", "--service", "acsmesh.v1.Remesher", "--deadline", "2"]
# SIGTERM drains: health NOT_SERVING, --drain-delay, then --grace-period for running calls.
STOPSIGNAL SIGTERM
ENTRYPOINT ["acsmesh-server"]
