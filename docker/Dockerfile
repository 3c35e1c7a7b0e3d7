# longjump master and worker in one image (Debian 12, the packages of deploy/install-deps.sh).
#   docker build -f docker/Dockerfile -t longjump .
#   docker run --rm longjump longjump-master --preset quick --out /data/quick
FROM debian:12 AS build
COPY deploy/install-deps.sh /src/deploy/install-deps.sh
RUN /src/deploy/install-deps.sh
COPY . /src
WORKDIR /src
RUN cmake --preset release -DLONGJUMP_BUILD_TESTS=OFF -DLONGJUMP_BUILD_BENCH=OFF \
 && cmake --build --preset release

FROM debian:12-slim
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libprotobuf32 libzmq5 libsodium23 libspdlog1.10 libfmt9 \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/build/bin/longjump-master /src/build/bin/longjump-worker /usr/local/bin/
RUN useradd --create-home --uid 10001 longjump && mkdir -p /data && chown longjump /data
USER longjump
WORKDIR /data
EXPOSE 5555
ENTRYPOINT []
CMD ["longjump-master", "--help"]
