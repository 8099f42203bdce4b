# hppm container image: hppmd (the planning daemon) and the hppm CLI.
# Build from the repository root:  docker build -f docker/Dockerfile -t hppm:latest .
#
# Stage 1 builds with exactly the set-up script the README uses (.ci/install-deps.sh), so
# what CI proves about that script is what this image relies on. Stage 2 holds only the
# installed tree and the runtime packages (HPPM_DEPS=runtime), and runs as a non-root user.

FROM debian:bookworm AS build
WORKDIR /src
# The set-up script first, alone, so the package layer is cached across source changes.
COPY .ci/install-deps.sh .ci/install-deps.sh
RUN bash .ci/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B /tmp/build -DCMAKE_BUILD_TYPE=Release \
          -DHPPM_BUILD_TESTS=OFF -DHPPM_BUILD_BENCH=OFF \
 && cmake --build /tmp/build -j"$(nproc)" \
 && cmake --install /tmp/build --prefix /opt/hppm \
 && rm -rf /opt/hppm/include /opt/hppm/lib   # build-only: headers, static libraries, CMake package

FROM debian:bookworm-slim AS runtime
COPY .ci/install-deps.sh /tmp/install-deps.sh
RUN HPPM_DEPS=runtime bash /tmp/install-deps.sh \
 && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
 && useradd --uid 10001 --user-group --no-create-home --shell /usr/sbin/nologin hppm
COPY --from=build /opt/hppm /opt/hppm
# share/hppm holds hppmd.json (default config), cyclonedds-*.xml (profiles) and maps/
# (the sample maps, preloaded below). The container profile discovers peers by unicast:
# set HPPM_DDS_PEERS to the server's host name in client containers (compose does).
ENV PATH=/opt/hppm/bin:${PATH} \
    CYCLONEDDS_URI=file:///opt/hppm/share/hppm/cyclonedds-container.xml
USER hppm:hppm
WORKDIR /tmp
STOPSIGNAL SIGTERM
# Healthy while hppmd's status loop runs and DDS accepts its status: it rewrites the health
# file after every status publication (status_period_ms, 0.5 s by default). No DDS identity
# is needed for the check, so it works on a secured domain too. A container started with
# another entrypoint (the CLI) has no health file: compose disables the check there.
HEALTHCHECK --interval=10s --timeout=3s --start-period=20s --retries=3 \
  CMD test -f /tmp/hppmd.health && test $(( $(date +%s) - $(stat -c %Y /tmp/hppmd.health) )) -lt 10
ENTRYPOINT ["hppmd"]
CMD ["--config", "/opt/hppm/share/hppm/hppmd.json", "--maps", "/opt/hppm/share/hppm/maps", \
     "--health-file", "/tmp/hppmd.health"]
