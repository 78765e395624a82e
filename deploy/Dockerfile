# One image for every nr5g-sam process: Debian bookworm with the packages of
# deploy/debian-packages.txt, the tree built with ./nr5g build. Each compose
# service (deploy/docker-compose.yml) runs it with a different command.
#   docker build -f deploy/Dockerfile -t nr5g-sam .      (from the repository root)
FROM debian:bookworm

ENV DEBIAN_FRONTEND=noninteractive
COPY deploy/debian-packages.txt /tmp/debian-packages.txt
RUN apt-get update \
 && apt-get install -y -q --no-install-recommends $(grep -v '^\s*#' /tmp/debian-packages.txt | grep -v '^\s*$' | grep -v '^docker-compose$') \
 && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/nr5g-sam
COPY . /opt/nr5g-sam
# ./nr5g setup finds every package present; the build goes to build/.
RUN rm -rf build build-* && ./nr5g build

ENTRYPOINT ["/opt/nr5g-sam/build/bin/nr5g_launch"]
CMD ["--help"]
