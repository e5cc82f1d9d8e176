# canyon: one image holding every canyon-* program, the configs and only the runtime libraries.
# BASE_IMAGE defaults to Debian 12 slim; docker/test builds a local one with debootstrap where no
# registry can be reached. Two ways to make it, with the same result under /usr/local:
#
#   docker build -f docker/Dockerfile -t canyon .          (from the repository root)
#     the default target, "runtime": the build stage installs Debian's build dependencies and
#     builds the server and clients with CMake (no tests, no benchmarks); the runtime stage takes
#     its binaries. About 20-45 min on 2 cores.
#
#   docker/stage build /tmp/canyon-stage                    (after scripts/build on Debian 12)
#   docker build -f docker/Dockerfile --target prebuilt -t canyon /tmp/canyon-stage
#     the "prebuilt" target: the binaries built on the host, staged by docker/stage, in the same
#     runtime stage (only apt-get of the runtime libraries: about a minute). The host must be
#     Debian 12 too (the same libraries); the build checks that every library resolves. This is
#     what docker/test builds. Docker with BuildKit and Podman/Buildah skip the stages a target
#     does not need, so this never compiles.
#
# Compiler output of the build stage is kept in a ccache cache mount between builds, so a rebuild
# after a source change recompiles only what changed (BuildKit or Podman/Buildah >= 1.24); the
# build tree itself is not kept in the layer.
ARG BASE_IMAGE=docker.io/library/debian:bookworm-slim

# Runtime libraries and settings, shared by both targets.
FROM ${BASE_IMAGE} AS runtime-base
ENV DEBIAN_FRONTEND=noninteractive
# Debian 12 names of the shared libraries the binaries link (checked with ldd in each target).
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends \
      libcholmod3 libspqr2 libsuitesparseconfig5 libgeographiclib23 libddsc0debian \
      libyaml-cpp0.7 libfmt9 libspdlog1.10 libsqlite3-0 \
    && rm -rf /var/lib/apt/lists/*
# Containers talk DDS over their own container network (see the config for the variables it
# reads: CANYON_DDS_INTERFACE, CANYON_PEER_*). Set CYCLONEDDS_URI to run elsewhere. The programs
# find their bundled loopback default at <bin>/../share/canyon.
ENV CYCLONEDDS_URI=file:///usr/local/share/canyon/cyclonedds-container.xml
WORKDIR /data
CMD ["canyon-server"]

# Target "prebuilt": the build context is a directory staged by docker/stage.
FROM runtime-base AS prebuilt
COPY . /usr/local/
# A missing runtime library must fail the build, not the first container that starts.
RUN missing="$(ldd /usr/local/bin/canyon-* | grep 'not found' || true)"; \
    if [ -n "$missing" ]; then echo "runtime libraries missing: $missing" >&2; exit 1; fi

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
COPY docker/stage docker/cyclonedds-container.xml docker/
ENV CCACHE_DIR=/root/.cache/ccache
RUN --mount=type=cache,target=/root/.cache/ccache \
    cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCANYON_BUILD_TESTS=OFF -DCANYON_BUILD_BENCHMARKS=OFF -DCANYON_BUILD_DDS=ON \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache \
    && cmake --build /build -j "$(nproc)" \
    && docker/stage /build /out \
    && rm -rf /build

# Target "runtime" (the default): the binaries of the build stage.
FROM runtime-base AS runtime
COPY --from=build /out/ /usr/local/
RUN missing="$(ldd /usr/local/bin/canyon-* | grep 'not found' || true)"; \
    if [ -n "$missing" ]; then echo "runtime libraries missing: $missing" >&2; exit 1; fi
