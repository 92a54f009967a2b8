# Two acsmesh-server replicas behind nginx with session affinity (docs/deployment.md).
#   docker compose -f docker/compose.yaml up --build      # clients: --server 127.0.0.1:8080
# nginx hashes the x-session-id metadata (docker/nginx/acsmesh.conf.template, the same file the
# loopback test runs); both replicas checkpoint sessions into one shared volume, so a session
# whose replica is gone resumes on the next one on the ring.
name: acsmesh

x-acsmesh-server: &acsmesh-server
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: acsmesh:dev
  restart: unless-stopped
  environment:
    ACSMESH_LISTEN: 0.0.0.0:50051
    ACSMESH_STATE_DIR: /var/lib/acsmesh
    ACSMESH_MAX_SESSIONS: "64"
    ACSMESH_MEMORY_BUDGET: "4294967296"
    ACSMESH_DRAIN_DELAY: "2"
    ACSMESH_GRACE_PERIOD: "600"
    # ACSMESH_TOKENS_FILE: /run/secrets/acsmesh-tokens   # with the secret below
  volumes:
    - acsmesh-state:/var/lib/acsmesh
  # Longer than --drain-delay + --grace-period: a running remesh may finish before SIGKILL.
  stop_grace_period: 610s
  expose: ["50051"]

services:
  acsmesh-1:
    <<: *acsmesh-server
  acsmesh-2:
    <<: *acsmesh-server
  nginx:
    build: nginx
    image: acsmesh-nginx:dev
    restart: unless-stopped
    environment:
      ACSMESH_PROXY_LISTEN: 0.0.0.0:8080
      ACSMESH_BACKENDS: acsmesh-1:50051 acsmesh-2:50051
    ports: ["127.0.0.1:8080:8080"]
    depends_on:
      acsmesh-1: {condition: service_healthy}
      acsmesh-2: {condition: service_healthy}

volumes:
  acsmesh-state: {}

# secrets:
#   acsmesh-tokens: {file: ./tokens.txt}   # "TOKEN [OWNER]" lines; add `secrets: [acsmesh-tokens]`
