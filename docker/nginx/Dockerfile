# The compose setup's gRPC proxy: Debian's nginx (1.22, as tested on loopback in
# tests/integration/service_nginx_affinity_test.sh) with acsmesh.conf.template.
# docker build -t acsmesh-nginx:dev docker/nginx
FROM debian:bookworm-slim
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends nginx-light \
 && rm -rf /var/lib/apt/lists/*
COPY acsmesh.conf.template render-conf.sh entrypoint.sh nginx.conf /etc/nginx/acsmesh/
# The rendered upstream file is written at start, by the unprivileged user.
RUN chown www-data:www-data /etc/nginx/acsmesh
USER www-data
EXPOSE 8080
ENTRYPOINT ["/etc/nginx/acsmesh/entrypoint.sh"]
