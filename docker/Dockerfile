# flatcutd in two stages. The build stage runs the same install script and build commands as CI and
# README's first command (tests/clients/compose_file_test.py checks that it runs nothing else); the
# runtime stage holds flatcutd, the flatcut tool and the Debian libraries they link, as a non-root user.
# From the repository root:  docker build -f docker/Dockerfile -t flatcut .   (or, in docker/: docker-compose up)
FROM debian:12 AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh
COPY . .
RUN cmake --preset release && cmake --build --preset release

FROM debian:12-slim AS runtime
# The shared libraries of flatcutd and flatcut (the test checks this list against ldd; GMP and MPFR
# are CGAL's, which a build without --as-needed links whole), curl for the health check.
RUN apt-get update \
 && apt-get install -y --no-install-recommends libopenmesh1 libprotobuf32 libssl3 zlib1g \
      libcholmod3 libamd2 libcamd2 libccolamd2 libcolamd2 libsuitesparseconfig5 libmetis5 libopenblas0-pthread \
      libgfortran5 libgomp1 libquadmath0 libpolyclipping22 libdxflib3 libcairo2 fonts-dejavu-core libnlopt0 libhiredis0.14 \
      libgmp10 libgmpxx4ldbl libmpfr6 curl \
 && rm -rf /var/lib/apt/lists/*
RUN useradd --system --uid 10001 --home-dir /var/lib/flatcut flatcut \
 && mkdir -p /var/lib/flatcut/data /var/lib/flatcut/results && chown -R flatcut:flatcut /var/lib/flatcut
COPY --from=build /src/build/bin/flatcutd /src/build/bin/flatcut /usr/local/bin/
USER flatcut
WORKDIR /var/lib/flatcut
# Listen on every interface inside the container; publish the port (or put the proxy) in front.
ENV FLATCUT_ADDR=0.0.0.0 FLATCUT_PORT=8080 FLATCUT_DATA_DIR=/var/lib/flatcut/data
VOLUME /var/lib/flatcut/data
EXPOSE 8080
# Shell form, so that the probe follows FLATCUT_PORT when a deployment sets another port.
HEALTHCHECK --interval=10s --timeout=3s --start-period=15s --retries=3 CMD curl -fsS "http://127.0.0.1:${FLATCUT_PORT}/healthz" || exit 1
# SIGTERM drains: new jobs get 503, running ones get FLATCUT_SHUTDOWN_GRACE_S, queued ones stay on disk.
STOPSIGNAL SIGTERM
ENTRYPOINT ["flatcutd"]
