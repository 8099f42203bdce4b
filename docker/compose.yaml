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

  # ROS 2 (README "Using hppmd from ROS 2"): hppmd with its ROS 2 face (--ros2) on the host
  # network, where ROS 2 nodes on rmw_cyclonedds_cpp (RMW_IMPLEMENTATION=rmw_cyclonedds_cpp)
  # find it by multicast discovery on the same ROS_DOMAIN_ID. It takes the map from /map
  # (e.g. nav2_map_server), serves nav_msgs/srv/GetPlan on /hppm/get_plan and publishes
  # /plan. Uncomment, then: docker compose -f docker/compose.yaml up -d hppmd-ros2
  # hppmd-ros2:
  #   <<: *hppm-image
  #   network_mode: host
  #   environment:
  #     CYCLONEDDS_URI: file:///opt/hppm/share/hppm/cyclonedds-host.xml
  #   command: ["--config", "/opt/hppm/share/hppm/hppmd.json", "--ros2",
  #             "--domain", "0"]         # = the robot's ROS_DOMAIN_ID
  #   stop_signal: SIGTERM
  #   stop_grace_period: 15s
  #   restart: unless-stopped
