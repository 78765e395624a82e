# The two containers of deploy/docker-compose.yml with DDS-Security on
# (docs/deploy.md, "DDS-Security"): each mounts the directory of
# `./nr5g security init` read-only and runs its stack with --set security=.
# Create the directory first, on the host:
#   ./nr5g security init security
#   docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.secure.yml up --build
# Each container only needs ca.pem, governance.p7s and the identity
# directories of its own processes; ca.key never has to leave the host that
# signs (mount a copy without it to be strict: docs/deploy.md).
version: "3.8"

services:
  mec:
    volumes:
      - ../results/compose:/opt/nr5g-sam/results/compose
      - ../security:/opt/nr5g-sam/security:ro
    command: ["/opt/nr5g-sam/deploy/stacks/mec_host.yaml",
              "--set", "scenario=${SCENARIO:-paper_fr1}", "--set", "profile=${PROFILE:-default}",
              "--set", "domain=${DOMAIN:-0}",
              "--set", "local_address=10.78.0.20", "--set", "peer_address=10.78.0.10",
              "--set", "security=/opt/nr5g-sam/security",
              "--set", "out=results/compose/mec", "--log-dir", "results/compose/mec/logs"]

  robot:
    volumes:
      - ../results/compose:/opt/nr5g-sam/results/compose
      - ../security:/opt/nr5g-sam/security:ro
    command: ["/opt/nr5g-sam/deploy/stacks/robot_host.yaml",
              "--set", "scenario=${SCENARIO:-paper_fr1}", "--set", "profile=${PROFILE:-default}",
              "--set", "rate=${RATE:-1}", "--set", "domain=${DOMAIN:-0}",
              "--set", "local_address=10.78.0.10", "--set", "peer_address=10.78.0.20",
              "--set", "security=/opt/nr5g-sam/security",
              "--set", "out=results/compose/robot", "--log-dir", "results/compose/robot/logs"]
