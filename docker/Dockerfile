# canyon: multi-stage image. The build stage installs Debian's build dependencies and builds the
# server and clients with CMake (no tests, no benchmarks); the runtime stage holds only the
# binaries, the configs and the runtime libraries. BASE_IMAGE defaults to Debian 12 slim;
# docker/test builds a local one with debootstrap where no registry can be reached.
#
#   docker build -f docker/Dockerfile -t canyon .          (from the repository root)
#
# Compiler output is kept in a ccache cache mount between builds, so a rebuild after a source
# change recompiles only what changed (BuildKit or Podman/Buildah >= 1.24); the build tree itself
# is not kept in the layer.
ARG BASE_IMAGE=docker.io/library/debian:bookworm-slim

FROM ${BASE_IMAGE} AS build
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends \
      build-essential cmake ninja-build pkg-config ca-certificates ccache \
      libeigen3-dev libsuitesparse-dev libgeographiclib-dev cyclonedds-dev cyclonedds-tools \
      libcli11-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libsqlite3-dev \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
# Only what the CMake build reads (tests/ is not added with CANYON_BUILD_TESTS=OFF), so an edit
# to tests or docs does not invalidate the build layer.
COPY CMakeLists.txt ./
COPY solver solver
COPY idl idl
COPY server server
COPY clients clients
COPY config config
ENV CCACHE_DIR=/root/.cache/ccache
RUN --mount=type=cache,target=/root/.cache/ccache \
    cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCANYON_BUILD_TESTS=OFF -DCANYON_BUILD_BENCHMARKS=OFF -DCANYON_BUILD_DDS=ON \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache \
    && cmake --build /build -j "$(nproc)" \
    && mkdir -p /out/bin \
    && find /build -maxdepth 3 -type f -name 'canyon-*' -perm -u+x -exec cp {} /out/bin/ \; \
    && strip /out/bin/* \
    && ls /out/bin \
    && rm -rf /build

FROM ${BASE_IMAGE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
# Debian 12 names of the shared libraries the binaries link (checked with ldd below).
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends \
      libcholmod3 libspqr2 libsuitesparseconfig5 libgeographiclib23 libddsc0debian \
      libyaml-cpp0.7 libfmt9 libspdlog1.10 libsqlite3-0 \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /out/bin/ /usr/local/bin/
# A missing runtime library must fail the build, not the first container that starts.
RUN missing="$(ldd /usr/local/bin/canyon-* | grep 'not found' || true)"; \
    if [ -n "$missing" ]; then echo "runtime libraries missing: $missing" >&2; exit 1; fi
COPY config /usr/local/share/canyon/config
# The loopback config is where the programs look for their bundled default (<bin>/../share/canyon).
COPY config/cyclonedds-loopback.xml /usr/local/share/canyon/cyclonedds-loopback.xml
COPY docker/cyclonedds-container.xml /usr/local/share/canyon/cyclonedds-container.xml
# Containers talk DDS over their own container network (see the config for the variables it
# reads: CANYON_DDS_INTERFACE, CANYON_PEER_*). Set CYCLONEDDS_URI to run elsewhere.
ENV CYCLONEDDS_URI=file:///usr/local/share/canyon/cyclonedds-container.xml
WORKDIR /data
CMD ["canyon-server"]
