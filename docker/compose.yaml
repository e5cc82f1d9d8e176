# canyon as containers: server, record and replay (and ctl / sim on demand) on one container
# network, talking DDS with docker/cyclonedds-container.xml (unicast to the peers by service name,
# interface eth0, no multicast). The network is internal: DDS stays between these containers.
#
#   docker compose -f docker/compose.yaml run --rm sim          # simulate data/sim.log (once)
#   docker compose -f docker/compose.yaml up                    # server + record + replay of it
#   docker compose -f docker/compose.yaml run --rm ctl --vehicle car1 set-window 5
#
# Settings (environment or an .env file next to this one):
#   CANYON_DATA     host directory mounted at /data (default ./data, next to this file)
#   CANYON_LOG      log to replay, relative to CANYON_DATA (default sim.log)
#   CANYON_VEHICLE  vehicle id the replay publishes as (default car1)
#   CANYON_RATE     replay pace, x real time (default 1)
# README.md ("Containers") explains how to run on a real network instead.
name: canyon

x-canyon: &canyon
  image: ${CANYON_IMAGE:-localhost/canyon:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  networks: [canyon]
  volumes:
    - ${CANYON_DATA:-./data}:/data
  environment:
    CYCLONEDDS_URI: file:///usr/local/share/canyon/cyclonedds-container.xml
    CANYON_DDS_INTERFACE: eth0

services:
  server:
    <<: *canyon
    command: ["canyon-server", "--estimator-config", "/usr/local/share/canyon/config/canyon.yaml"]
    stop_grace_period: 60s        # it drains and publishes the final states on SIGTERM

  record:
    <<: *canyon
    depends_on: [server]
    # --append: a restarted recorder continues the same recording.
    command: ["canyon-record", "--output", "/data/recording", "--append"]
    stop_grace_period: 30s

  replay:
    <<: *canyon
    depends_on: [server, record]
    command: ["canyon-replay", "/data/${CANYON_LOG:-sim.log}", "--vehicle", "${CANYON_VEHICLE:-car1}",
              "--rate", "${CANYON_RATE:-1}"]

  ctl:
    <<: *canyon
    profiles: [tools]
    entrypoint: ["canyon-ctl"]
    command: ["status"]

  sim:
    <<: *canyon
    profiles: [tools]
    command: ["canyon-sim", "-s", "/usr/local/share/canyon/config/scenarios/urban_canyon.yaml",
              "-o", "/data/sim.log"]

networks:
  canyon:
    internal: true
