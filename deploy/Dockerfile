# The dronerl image: built on Debian 12 with the same packages as deploy/install-deps.sh, then
# only the three programs and their runtime libraries in a slim Debian 12 image that runs as a
# non-root user. Used by deploy/k8s/ for the learner and the workers.
#   docker build -f deploy/Dockerfile -t dronerl:0.1.0 .
FROM debian:12 AS build
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake pkg-config libeigen3-dev libbullet-dev libzmq3-dev cppzmq-dev \
      libprotobuf-dev protobuf-compiler libspdlog-dev libgtest-dev libyaml-cpp-dev libcli11-dev \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDRONERL_MARCH=x86-64-v3 \
    && cmake --build build -j"$(nproc)" --target dronerl dronerl-learner dronerl-worker \
    && strip --strip-debug build/bin/dronerl build/bin/dronerl-learner build/bin/dronerl-worker

FROM debian:12-slim
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libzmq5 libprotobuf32 libbullet3.24 libspdlog1.10 libfmt9 libyaml-cpp0.7 \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --gid 10001 dronerl \
    && useradd --uid 10001 --gid 10001 --no-create-home --home-dir /var/lib/dronerl dronerl \
    && mkdir -p /var/lib/dronerl && chown dronerl:dronerl /var/lib/dronerl
COPY --from=build /src/build/bin/dronerl /src/build/bin/dronerl-learner /src/build/bin/dronerl-worker /usr/local/bin/
COPY --from=build /src/configs /usr/share/dronerl/configs
USER 10001:10001
WORKDIR /var/lib/dronerl
# control (ROUTER), weights (PUB), status (REP): the ports of deploy/k8s/configmap.yaml
EXPOSE 5555 5556 5557
ENTRYPOINT ["/usr/local/bin/dronerl"]
CMD ["--help"]
