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
# SWARM_DDS_PROFILE=swarm_unicast with SWARM_DDS_PEER_HOSTS (the services'
# names, resolved here into SWARM_DDS_PEERS) discovers the peers by unicast,
# without the server: what docker/compose.secure.yaml uses for DDS-Security.
#
# With SWARM_HOLD=1 a role that finished stays up until it is stopped, so
# that `docker compose up --exit-code-from monitor` ends with the monitor's
# status, not with the first agent to finish, and, when a role fails or its
# process is killed, not before the others (the monitor first) have named it:
# the monitor exits 1 with the cause within a few seconds, and compose with it.
# The role's own end is printed first ("swarm-entrypoint: ...").
set -u
own_ip() { hostname -i | awk '{ print $1 }'; }
if [ "${1:-}" = discovery-server ]; then
  # PID 1 gets no default signal handlers, and the server only stops on
  # SIGINT: run it as a child and turn SIGTERM (docker stop, compose down)
  # into SIGINT, so that it stops at once instead of being killed after 10 s.
  fast-discovery-server -i 0 -l "$(own_ip)" -p "${SWARM_DDS_DISCOVERY_PORT:-11811}" &
  server=$!
  trap 'kill -INT "$server" 2>/dev/null' TERM INT
  wait "$server"
  rc=$?
  # A trapped signal interrupts wait: wait once more for the server's own end.
  kill -0 "$server" 2>/dev/null && wait "$server"
  exit 0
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
if [ "${SWARM_DDS_PROFILE:-}" = swarm_unicast ] && [ -z "${SWARM_DDS_PEERS:-}" ]; then
  peers=""
  for host in ${SWARM_DDS_PEER_HOSTS:?set SWARM_DDS_PEER_HOSTS or SWARM_DDS_PEERS}; do
    ip=""
    for _ in $(seq 1 60); do  # a container's name resolves once it has started
      ip=$(getent hosts "$host" | awk '{ print $1; exit }')
      [ -n "$ip" ] && break
      sleep 0.5
    done
    [ -n "$ip" ] || { echo "swarm-entrypoint: cannot resolve the peer '$host' (SWARM_DDS_PEER_HOSTS)" >&2; exit 1; }
    peers="$peers${peers:+,}$ip"
  done
  export SWARM_DDS_PEERS="$peers"
fi
if [ -z "${SWARM_DDS_INTERFACE:-}" ]; then
  SWARM_DDS_INTERFACE=$(own_ip)
  export SWARM_DDS_INTERFACE
fi
# The role runs as a child so that a SIGTERM from compose reaches it (and it
# says so) and so that its end can be reported here.
"$@" &
child=$!
trap 'kill -TERM "$child" 2>/dev/null' TERM INT
wait "$child"
rc=$?
if kill -0 "$child" 2>/dev/null; then
  wait "$child"  # a trapped signal interrupted wait
  rc=$?
fi
trap - TERM INT
if [ "$rc" -gt 128 ] && [ "$rc" -ne 143 ] && [ "$rc" -ne 130 ]; then
  echo "swarm-entrypoint: $1 was killed by signal $((rc - 128)) (exit $rc)" >&2
elif [ "$rc" -ne 0 ]; then
  echo "swarm-entrypoint: $1 exited with code $rc" >&2
fi
if [ "${SWARM_HOLD:-0}" = 1 ]; then
  trap 'exit "$rc"' TERM INT
  while :; do sleep 3600 & wait $!; done
fi
exit "$rc"
