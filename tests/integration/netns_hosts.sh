# Hosts made of network namespaces, for tests/integration/multihost_test.sh
# and tools/bench-multihost.sh (sourced, not run). With $tag, $net and $tmp
# set: netns_hosts K makes hosts $tag-h1..$tag-hK at $net.1..$net.K, joined by
# a bridge in $tag-sw, with no route out, each with its own /dev/shm (a tmpfs
# at $tmp/shm-hK), so Fast DDS's shared memory works within a host and not
# across hosts; netns_cleanup K removes them; on HOST ENV... CMD... runs CMD
# on a host (exec all the way down: the PID of `on ... &` is CMD's own).
netns_hosts() {
  local count=$1 k h
  ip netns add "$tag-sw" || return 1
  ip -n "$tag-sw" link add br0 type bridge
  ip -n "$tag-sw" link set br0 up
  for k in $(seq 1 "$count"); do
    h="$tag-h$k"
    ip netns add "$h"
    ip link add "$tag-v$k" type veth peer name "$tag-p$k"
    ip link set "$tag-v$k" netns "$h"
    ip link set "$tag-p$k" netns "$tag-sw"
    ip -n "$h" link set "$tag-v$k" name eth0
    ip -n "$h" addr add "$net.$k/24" dev eth0
    ip -n "$h" link set eth0 up
    ip -n "$h" link set lo up
    ip -n "$h" route add 224.0.0.0/4 dev eth0   # multicast discovery stays on the bridge
    ip -n "$tag-sw" link set "$tag-p$k" master br0
    ip -n "$tag-sw" link set "$tag-p$k" up
    mkdir -p "$tmp/shm-h$k"
    mount -t tmpfs "swarm-shm-$tag-h$k" "$tmp/shm-h$k"
  done
}

netns_cleanup() {
  local count=$1 k p
  for k in $(seq 1 "$count"); do
    # Whatever still runs on the host (a run whose PIDs a subshell kept, when
    # the test is interrupted): only our own processes live in our namespaces.
    for p in $(ip netns pids "$tag-h$k" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
    ip netns del "$tag-h$k" 2>/dev/null
    umount "$tmp/shm-h$k" 2>/dev/null
  done
  ip netns del "$tag-sw" 2>/dev/null
}

on() {
  local host=$1; shift
  exec ip netns exec "$tag-$host" unshare --mount sh -c 'mount --bind "$0" /dev/shm && exec env "$@"' "$tmp/shm-$host" "$@"
}
