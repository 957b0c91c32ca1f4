# The dronerl image: built on Debian 12 with the same packages as deploy/install-deps.sh, then
# only the four programs (dronerl, dronerl-learner, dronerl-worker, dronerl-relay) and their
# runtime libraries in a slim Debian 12 image that runs as a non-root user, with tini as PID 1
# (signals reach the program, zombies are reaped). Used by deploy/k8s/ for the learner, the
# workers and the per-node relays. Built and run with podman by
# deploy/container-image.sh and tests/cluster/containers_test.sh, kube_play_test.sh.
#   docker build -f deploy/Dockerfile -t dronerl:0.1.0 .   (--cpuset-cpus 0 compiles on one core)
FROM debian:12 AS build
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake pkg-config libeigen3-dev libbullet-dev libzmq3-dev cppzmq-dev \
      libprotobuf-dev protobuf-compiler libspdlog-dev libgtest-dev libyaml-cpp-dev libcli11-dev \
      libcpp-httplib-dev nlohmann-json3-dev libjs-d3 \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# tests/ is not in the context (.dockerignore): the image builds no test, nor the Python module.
RUN mkdir -p tests && echo "# no tests in the image" > tests/CMakeLists.txt \
    && cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDRONERL_MARCH=x86-64-v3 -DDRONERL_PYTHON=OFF \
    && cmake --build build -j"$(nproc)" --target dronerl dronerl-learner dronerl-worker dronerl-relay \
    && strip --strip-debug build/bin/dronerl build/bin/dronerl-learner build/bin/dronerl-worker \
         build/bin/dronerl-relay

FROM debian:12-slim
# /var/lib/dronerl/run, the run directory's mount point, belongs to the user, so that a fresh
# named volume mounted there does too (podman copies the owner up; Kubernetes uses fsGroup).
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libzmq5 libprotobuf32 libbullet3.24 libspdlog1.10 libfmt9 libyaml-cpp0.7 \
      tini \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --gid 10001 dronerl \
    && useradd --uid 10001 --gid 10001 --no-create-home --home-dir /var/lib/dronerl dronerl \
    && mkdir -p /var/lib/dronerl/run && chown -R dronerl:dronerl /var/lib/dronerl
COPY --from=build /src/build/bin/dronerl /src/build/bin/dronerl-learner /src/build/bin/dronerl-worker \
     /src/build/bin/dronerl-relay /usr/local/bin/
COPY --from=build /src/configs /usr/share/dronerl/configs
USER 10001:10001
WORKDIR /var/lib/dronerl
# control (ROUTER), weights (PUB), status (REP), metrics (HTTP): the learner's ports of
# deploy/k8s/configmap.yaml; 5560: the relay's (deploy/k8s/relay.yaml)
EXPOSE 5555 5556 5557 9464 5560
# tini is PID 1: it forwards SIGTERM to the program and reaps zombies. The program is the
# command: dronerl (the default), dronerl-learner, dronerl-worker or dronerl-relay, with their flags.
ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
ENTRYPOINT ["/usr/bin/tini", "--"]
CMD ["dronerl", "--help"]
