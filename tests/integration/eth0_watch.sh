# Sourced by the integration tests: counts the DDS packets that leave by
# eth0 while a test runs, and only those, so that other traffic on the
# machine (apt, pip, anything else) cannot fail a test. An nftables table of
# the test's own counts, in the output hook (this host's processes) and the
# forward hook (containers and namespaces routed out): UDP to a DDS port
# (Fast DDS uses 7400 and up for every domain) or to any multicast group.
# Falls back to eth0's whole tx_packets counter when nft cannot be used.
#   eth0_watch_start; ...; n=$(eth0_watch_count); eth0_watch_stop
eth0_watch_table="swarm_eth0_watch_$$"
eth0_watch_mode=none
eth0_watch_start() {
  if [ ! -e /sys/class/net/eth0 ]; then eth0_watch_mode=none; return; fi
  if command -v nft >/dev/null && nft -f - 2>/dev/null <<NFT
table inet $eth0_watch_table {
  counter dds { }
  chain out {
    type filter hook output priority 0; policy accept;
    oifname "eth0" udp dport 7400-65535 counter name dds
    oifname "eth0" ip daddr 224.0.0.0/4 counter name dds
  }
  chain forwarded {
    type filter hook forward priority 0; policy accept;
    oifname "eth0" udp dport 7400-65535 counter name dds
    oifname "eth0" ip daddr 224.0.0.0/4 counter name dds
  }
}
NFT
  then
    eth0_watch_mode=nft
  else
    eth0_watch_mode=tx
    eth0_watch_tx0=$(cat /sys/class/net/eth0/statistics/tx_packets)
  fi
}
# Packets counted since eth0_watch_start ("none" without eth0).
eth0_watch_count() {
  case $eth0_watch_mode in
    nft) nft list counter inet "$eth0_watch_table" dds | sed -n 's/.*packets \([0-9]*\).*/\1/p' ;;
    tx) echo $(( $(cat /sys/class/net/eth0/statistics/tx_packets) - eth0_watch_tx0 )) ;;
    *) echo none ;;
  esac
}
# What was counted, in words.
eth0_watch_what() {
  case $eth0_watch_mode in
    nft) echo "DDS packets (UDP to port 7400+ or multicast) out of eth0, nftables counter" ;;
    tx) echo "packets out of eth0 (all of them: no nft here)" ;;
    *) echo "no eth0" ;;
  esac
}
eth0_watch_stop() {
  [ "$eth0_watch_mode" = nft ] && nft delete table inet "$eth0_watch_table" 2>/dev/null
  eth0_watch_mode=none
  return 0
}
