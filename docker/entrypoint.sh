#!/bin/sh
# Container entrypoint for every role.
#
# DDS in containers: the project's discovery-server profile, with the server
# in its own container (`discovery-server` role, Fast DDS's fast-discovery-server
# from fastdds-tools). SWARM_DDS_DISCOVERY_HOST names that container (compose
# service name, resolved here, since Fast DDS locators take IP addresses);
# compose's network is internal, so there is no route for multicast discovery.
# Set SWARM_DDS_PROFILE / SWARM_DDS_DISCOVERY_SERVER / SWARM_DDS_INTERFACE to
# override (e.g. swarm_multicast on a network that routes multicast).
#
# With SWARM_HOLD=1 a role that finished successfully stays up until it is
# stopped, so that `docker compose up --exit-code-from monitor` ends with the
# monitor's status, not with the first agent to finish.
set -u
own_ip() { hostname -i | awk '{ print $1 }'; }
if [ "${1:-}" = discovery-server ]; then
  exec fast-discovery-server -i 0 -l "$(own_ip)" -p "${SWARM_DDS_DISCOVERY_PORT:-11811}"
fi
if [ -z "${SWARM_DDS_PROFILE:-}" ] && [ -n "${SWARM_DDS_DISCOVERY_HOST:-}" ]; then
  export SWARM_DDS_PROFILE=swarm_discovery_server
fi
if [ "${SWARM_DDS_PROFILE:-}" = swarm_discovery_server ] && [ -z "${SWARM_DDS_DISCOVERY_SERVER:-}" ]; then
  host=${SWARM_DDS_DISCOVERY_HOST:?set SWARM_DDS_DISCOVERY_HOST or SWARM_DDS_DISCOVERY_SERVER}
  ip=""
  for _ in $(seq 1 60); do
    ip=$(getent hosts "$host" | awk '{ print $1; exit }')
    [ -n "$ip" ] && break
    sleep 0.5
  done
  [ -n "$ip" ] || { echo "swarm-entrypoint: cannot resolve the discovery server '$host'" >&2; exit 1; }
  export SWARM_DDS_DISCOVERY_SERVER="$ip:${SWARM_DDS_DISCOVERY_PORT:-11811}"
fi
if [ -z "${SWARM_DDS_INTERFACE:-}" ]; then
  SWARM_DDS_INTERFACE=$(own_ip)
  export SWARM_DDS_INTERFACE
fi
"$@"
rc=$?
if [ "$rc" -eq 0 ] && [ "${SWARM_HOLD:-0}" = 1 ]; then
  trap 'exit 0' TERM INT
  while :; do sleep 3600 & wait $!; done
fi
exit "$rc"
