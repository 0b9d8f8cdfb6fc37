# One image for every role (leader, plant, agent, monitor), built in two stages.
# Base: debian:bookworm. Where no registry is reachable, docker/make-base-image.sh
# builds that tag locally with debootstrap first; elsewhere `docker build` pulls it.
# Build from the repository root: docker build -f docker/Dockerfile -t swarm .
ARG BASE=debian:bookworm
# Link-time optimisation of the binaries (CMakeLists.txt, SWARM_LTO): on, as in
# a release build; the compose test turns it off to build faster
# (--build-arg SWARM_LTO=OFF), the results being the same.
ARG SWARM_LTO=ON

FROM ${BASE} AS build
ARG SWARM_LTO
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      cmake g++ make libeigen3-dev libspectra-dev libprotobuf-dev protobuf-compiler libfastrtps-dev fastddsgen nlohmann-json3-dev \
      libcli11-dev libspdlog-dev zlib1g-dev \
 && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DSWARM_BUILD_TESTS=OFF -DSWARM_LTO="${SWARM_LTO}" >/dev/null \
 && cmake --build /build -j"$(nproc)" --target swarm swarm_leader swarm_plant swarm_agent swarm_monitor \
 && mkdir -p /out/bin \
 && cp /build/cli/swarm /build/leader/swarm_leader /build/plant/swarm_plant /build/agents/swarm_agent \
       /build/monitor/swarm_monitor /out/bin/

FROM ${BASE}
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libprotobuf32 libspdlog1.10 libfmt9 zlib1g libstdc++6 gnuplot-nox fastdds-tools \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /out/bin/ /usr/local/bin/
COPY dds/profiles/swarm_profiles.xml /etc/swarm/swarm_profiles.xml
COPY scenarios/ /usr/local/share/swarm/scenarios/
COPY docker/entrypoint.sh /usr/local/bin/swarm-entrypoint
ENV SWARM_DDS_PROFILES_FILE=/etc/swarm/swarm_profiles.xml
ENTRYPOINT ["/usr/local/bin/swarm-entrypoint"]
CMD ["swarm", "--help"]
