# Three hppmd on one DDS domain, secured with DDS Security, on a Docker bridge network with
# unicast discovery (config/cyclonedds-fleet.xml + config/security/cyclonedds-secure.xml).
# Every server keeps its uploaded maps in its own volume (map store) and shares the load;
# clients pick the least loaded server and fail over when one dies (docs/multi-server.md).
#
# Once, on the host, make the deployment's PKI (nothing secret is in the repository):
#   config/security/make-pki.sh --out docker/pki --domains 0 \
#       server:hppmd-1 server:hppmd-2 server:hppmd-3 planner-client:planner map-operator:operator
#   chmod -R a+rX docker/pki/identity_ca.pem docker/pki/permissions_ca.pem docker/pki/governance.p7s
#   (the containers run as uid 10001: chown -R 10001 docker/pki/identities, or mount per identity)
# Then, from the repository root:
#   docker compose -f docker/compose.yaml up -d --build hppmd-1 hppmd-2 hppmd-3
#   docker compose -f docker/compose.yaml ps                      # health: starting -> healthy
#   docker compose -f docker/compose.yaml run --rm status         # hppm status (planner-client)
#   docker compose -f docker/compose.yaml run --rm plan           # a batch, spread over 3 servers
#   docker compose -f docker/compose.yaml run --rm upload         # hppm maps upload (map-operator)
#   docker compose -f docker/compose.yaml down                    # SIGTERM, clean stops
# See docker/README.md for host networking, multi-host set-ups and an unsecured demo.
name: hppm

x-hppm-image: &hppm-image
  image: hppm:latest
  volumes:
    - ./pki:/run/hppm/pki:ro

x-server: &server
  <<: *hppm-image
  stop_signal: SIGTERM
  stop_grace_period: 15s   # > shutdown_grace_ms: in-flight requests still get replies
  restart: unless-stopped

x-secure-env: &secure-env
  CYCLONEDDS_URI: file:///opt/hppm/share/hppm/cyclonedds-fleet.xml,file:///opt/hppm/share/hppm/security/cyclonedds-secure.xml
  HPPM_SECURITY_DIR: /run/hppm/pki
  HPPM_DDS_PEER_1: hppmd-1
  HPPM_DDS_PEER_2: hppmd-2
  HPPM_DDS_PEER_3: hppmd-3

services:
  hppmd-1:
    <<: *server
    build:
      context: ..
      dockerfile: docker/Dockerfile
    hostname: hppmd-1
    environment: {<<: *secure-env, HPPM_IDENTITY: hppmd-1}
    command: ["--config", "/opt/hppm/share/hppm/hppmd.json", "--maps", "/opt/hppm/share/hppm/maps",
              "--domain", "0", "--server-id", "hppmd-1", "--map-store", "/var/lib/hppm/maps",
              "--health-file", "/tmp/hppmd.health"]
    volumes: ["./pki:/run/hppm/pki:ro", "maps-1:/var/lib/hppm/maps"]

  hppmd-2:
    <<: *server
    hostname: hppmd-2
    environment: {<<: *secure-env, HPPM_IDENTITY: hppmd-2}
    command: ["--config", "/opt/hppm/share/hppm/hppmd.json", "--maps", "/opt/hppm/share/hppm/maps",
              "--domain", "0", "--server-id", "hppmd-2", "--map-store", "/var/lib/hppm/maps",
              "--health-file", "/tmp/hppmd.health"]
    volumes: ["./pki:/run/hppm/pki:ro", "maps-2:/var/lib/hppm/maps"]

  hppmd-3:
    <<: *server
    hostname: hppmd-3
    environment: {<<: *secure-env, HPPM_IDENTITY: hppmd-3}
    command: ["--config", "/opt/hppm/share/hppm/hppmd.json", "--maps", "/opt/hppm/share/hppm/maps",
              "--domain", "0", "--server-id", "hppmd-3", "--map-store", "/var/lib/hppm/maps",
              "--health-file", "/tmp/hppmd.health"]
    volumes: ["./pki:/run/hppm/pki:ro", "maps-3:/var/lib/hppm/maps"]

  status:
    <<: *hppm-image
    depends_on: [hppmd-1, hppmd-2, hppmd-3]
    environment: {<<: *secure-env, HPPM_IDENTITY: planner}
    entrypoint: ["hppm"]
    command: ["--domain", "0", "status"]
    healthcheck: {disable: true}
    restart: "no"

  plan:
    <<: *hppm-image
    depends_on: [hppmd-1, hppmd-2, hppmd-3]
    environment: {<<: *secure-env, HPPM_IDENTITY: planner}
    entrypoint: ["hppm"]
    command: ["--domain", "0", "plan", "--map", "paper-200-s1",
              "--queries", "/opt/hppm/share/hppm/maps/paper-200-s1.queries.json", "--json"]
    healthcheck: {disable: true}
    restart: "no"

  upload:
    <<: *hppm-image
    depends_on: [hppmd-1, hppmd-2, hppmd-3]
    environment: {<<: *secure-env, HPPM_IDENTITY: operator}
    entrypoint: ["hppm"]
    command: ["--domain", "0", "maps", "upload", "/opt/hppm/share/hppm/maps/paper-200-s1.map.json"]
    healthcheck: {disable: true}
    restart: "no"

  # ROS 2 (README "Using hppmd from ROS 2"): hppmd with its ROS 2 face (--ros2) on the host
  # network, where ROS 2 nodes on rmw_cyclonedds_cpp (RMW_IMPLEMENTATION=rmw_cyclonedds_cpp)
  # find it by multicast discovery on the same ROS_DOMAIN_ID. It takes the map from /map
  # (e.g. nav2_map_server), serves nav_msgs/srv/GetPlan on /hppm/get_plan and publishes
  # /plan. ROS 2 nodes without DDS Security cannot talk to a secured domain: this one runs
  # unsecured. Uncomment, then: docker compose -f docker/compose.yaml up -d hppmd-ros2
  # hppmd-ros2:
  #   <<: *hppm-image
  #   network_mode: host
  #   environment:
  #     CYCLONEDDS_URI: file:///opt/hppm/share/hppm/cyclonedds-host.xml
  #   command: ["--config", "/opt/hppm/share/hppm/hppmd.json", "--ros2",
  #             "--domain", "0", "--health-file", "/tmp/hppmd.health"]
  #   stop_signal: SIGTERM
  #   stop_grace_period: 15s
  #   restart: unless-stopped

volumes:
  maps-1:
  maps-2:
  maps-3:
