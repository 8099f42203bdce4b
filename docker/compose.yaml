# hppmd plus two one-shot client queries, on a Docker bridge network with unicast DDS
# discovery (config/cyclonedds-container.xml). From the repository root:
#   docker compose -f docker/compose.yaml up --build hppmd        # the server
#   docker compose -f docker/compose.yaml run --rm status         # hppm status
#   docker compose -f docker/compose.yaml run --rm plan           # hppm plan ... --json
#   docker compose -f docker/compose.yaml down                    # SIGTERM, clean stop
# See docker/README.md for host networking instead of the bridge.
name: hppm

x-hppm-image: &hppm-image
  image: hppm:latest
  environment:
    CYCLONEDDS_URI: file:///opt/hppm/share/hppm/cyclonedds-container.xml
    # Clients send discovery to the server's service name; the server answers the
    # locators the clients announce.
    HPPM_DDS_PEERS: hppmd

services:
  hppmd:
    <<: *hppm-image
    build:
      context: ..
      dockerfile: docker/Dockerfile
    hostname: hppmd
    command: ["--config", "/opt/hppm/share/hppm/hppmd.json",
              "--maps", "/opt/hppm/share/hppm/maps", "--domain", "0"]
    environment:
      CYCLONEDDS_URI: file:///opt/hppm/share/hppm/cyclonedds-container.xml
      HPPM_DDS_PEERS: localhost
    stop_signal: SIGTERM
    stop_grace_period: 15s   # > shutdown_grace_ms: in-flight requests still get replies
    restart: unless-stopped

  status:
    <<: *hppm-image
    depends_on: [hppmd]
    entrypoint: ["hppm"]
    command: ["--domain", "0", "status"]
    restart: "no"

  plan:
    <<: *hppm-image
    depends_on: [hppmd]
    entrypoint: ["hppm"]
    command: ["--domain", "0", "plan", "--map", "paper-200-s1",
              "--queries", "/opt/hppm/share/hppm/maps/paper-200-s1.queries.json", "--json"]
    restart: "no"
