# The arches pipeline in containers: one generator run, analyzer workers, the SQLite store.
#   docker compose -f docker/compose.yaml up              (compose v2: two analyzer replicas)
#   docker-compose --compatibility -f docker/compose.yaml up   (compose v1 honours replicas this way)
#   docker stack deploy -c docker/compose.yaml arches     (Docker Swarm; build the image first)
# Sizes come from the environment: ARCHES_PRESET, ARCHES_N, ARCHES_CYCLES, ARCHES_SAMPLE_EVERY,
# ARCHES_SEED. The database ends up in the `arches-data` volume as /data/arches.db.
# Every socket is CURVE-encrypted and authenticated: the one-shot `keys` service makes a key pair
# per component in the `arches-keys` volume (kept across runs), each service reads its own
# secret key from there, and the store admits only the listed public keys. See docs/pipeline.md.
version: "3.8"

x-arches-image: &arches-image
  image: ${ARCHES_IMAGE:-arches:latest}
  networks: [pipeline]

services:
  keys:
    <<: *arches-image
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command: >-
      sh -c 'test -s /keys/store.key || arches-store keygen --dir /keys store generator analyzer'
    volumes:
      - arches-keys:/keys
    restart: "no"
    deploy:
      restart_policy: {condition: on-failure}

  store:
    <<: *arches-image
    # Inside a container the stable parts bind every interface of the private network, so
    # they must authenticate: only the generator's and the analyzers' keys are admitted.
    command: >-
      arches-store serve --db /data/arches.db
      --results tcp://0.0.0.0:5556 --control tcp://0.0.0.0:5557
      --curve-key /keys/store.key --curve-allow /keys
      --exit-after-streams 1
    volumes:
      - arches-data:/data
      - arches-keys:/keys:ro
    depends_on:
      keys: {condition: service_completed_successfully}
    restart: "no"
    deploy:
      replicas: 1
      restart_policy: {condition: on-failure}
      placement:
        constraints: ["node.role == manager"]   # the volume lives where the store runs

  generator:
    <<: *arches-image
    command: >-
      arches-generator shake --preset ${ARCHES_PRESET:-phi0.580} --n ${ARCHES_N:-2200}
      --equilibrate 0 --cycles ${ARCHES_CYCLES:-6} --sample-every ${ARCHES_SAMPLE_EVERY:-2}
      --seed ${ARCHES_SEED:-1} --overwrite --output /tmp/run.pb
      --stream tcp://0.0.0.0:5555 --store-control tcp://store:5557
      --curve-key /keys/generator.key --curve-allow /keys/analyzer.pub --store-key /keys/store.pub
    volumes:
      - arches-keys:/keys:ro
    depends_on:
      keys: {condition: service_completed_successfully}
      store: {condition: service_started}
    restart: "no"
    deploy:
      replicas: 1
      restart_policy: {condition: on-failure}

  analyzer:
    <<: *arches-image
    command: >-
      arches-analyzer worker --input tcp://generator:5555 --results tcp://store:5556
      --curve-key /keys/analyzer.key --store-key /keys/store.pub --producer-key /keys/generator.pub
      --idle-exit 60
    volumes:
      - arches-keys:/keys:ro
    depends_on:
      keys: {condition: service_completed_successfully}
      store: {condition: service_started}
      generator: {condition: service_started}
    restart: "no"
    deploy:
      replicas: 2   # scale with --scale analyzer=N (or edit this for Swarm)
      restart_policy: {condition: on-failure}

volumes:
  arches-data:
  arches-keys:

networks:
  pipeline:
