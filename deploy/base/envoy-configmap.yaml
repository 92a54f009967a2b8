# Envoy: the gRPC-aware load balancer. Ring hash on the x-session-id metadata, so a session's
# calls (CreateSession included: the clients propose the id in it) all reach one pod; TLS ends
# here (Secret acsmesh-tls), pods serve plaintext inside the cluster so that native gRPC probes
# work (they cannot do TLS).
apiVersion: v1
kind: ConfigMap
metadata:
  name: acsmesh-envoy
data:
  envoy.yaml: |
    admin:
      address:
        socket_address: {address: 127.0.0.1, port_value: 9901}
    static_resources:
      listeners:
        - name: grpc
          address:
            socket_address: {address: 0.0.0.0, port_value: 8443}
          filter_chains:
            - transport_socket:
                name: envoy.transport_sockets.tls
                typed_config:
                  "@type": type.googleapis.com/envoy.extensions.transport_sockets.tls.v3.DownstreamTlsContext
                  common_tls_context:
                    alpn_protocols: [h2]
                    tls_certificates:
                      - certificate_chain: {filename: /etc/envoy-tls/tls.crt}
                        private_key: {filename: /etc/envoy-tls/tls.key}
              filters:
                - name: envoy.filters.network.http_connection_manager
                  typed_config:
                    "@type": type.googleapis.com/envoy.extensions.filters.network.http_connection_manager.v3.HttpConnectionManager
                    stat_prefix: acsmesh
                    codec_type: HTTP2
                    # Uploads and Remesh streams may run long: no idle cut below an hour.
                    stream_idle_timeout: 3600s
                    http2_protocol_options: {max_concurrent_streams: 256}
                    route_config:
                      virtual_hosts:
                        - name: acsmesh
                          domains: ["*"]
                          routes:
                            - match: {prefix: /}
                              route:
                                cluster: acsmesh-server
                                timeout: 0s  # no route timeout: the clients' deadlines apply
                                hash_policy:
                                  - header: {header_name: x-session-id}
                                # No retry_policy: a stateful call is never replayed elsewhere.
                    http_filters:
                      - name: envoy.filters.http.router
                        typed_config:
                          "@type": type.googleapis.com/envoy.extensions.filters.http.router.v3.Router
      clusters:
        - name: acsmesh-server
          type: STRICT_DNS  # the headless Service: one endpoint per ready pod
          dns_refresh_rate: 5s
          lb_policy: RING_HASH
          ring_hash_lb_config: {minimum_ring_size: 1024}
          typed_extension_protocol_options:
            envoy.extensions.upstreams.http.v3.HttpProtocolOptions:
              "@type": type.googleapis.com/envoy.extensions.upstreams.http.v3.HttpProtocolOptions
              explicit_http_config:
                http2_protocol_options: {}
          health_checks:
            - timeout: 2s
              interval: 5s
              unhealthy_threshold: 2
              healthy_threshold: 1
              grpc_health_check: {service_name: acsmesh.v1.Remesher}
          load_assignment:
            cluster_name: acsmesh-server
            endpoints:
              - lb_endpoints:
                  - endpoint:
                      address:
                        socket_address: {address: acsmesh-server, port_value: 50051}
