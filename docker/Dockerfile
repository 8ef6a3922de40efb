# Multi-stage image holding the three executables (arches-generator, arches-analyzer, arches-store).
# Build from the repository root:  docker build -f docker/Dockerfile -t arches:latest .
FROM debian:bookworm-slim AS build
# The build packages come from the same list the README's set-up installs (a layer of its own, so
# a source change does not reinstall them).
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh --build-only && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DARCHES_BUILD_TESTS=OFF -DARCHES_BUILD_BENCHMARKS=OFF \
 && cmake --build /build -j "$(nproc)" \
 && cmake --install /build --prefix /opt/arches

FROM debian:bookworm-slim AS runtime
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libprotobuf32 libzmq5 libsqlite3-0 libspdlog1.10 libfmt9 sqlite3 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --create-home --uid 10001 arches \
 && mkdir -p /data /keys && chown arches /data /keys && chmod 700 /keys
COPY --from=build /opt/arches /opt/arches
ENV PATH=/opt/arches/bin:$PATH
USER arches
WORKDIR /data
VOLUME /data
