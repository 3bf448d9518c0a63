#!/usr/bin/env bash
# Writes the DDS profile of one host of a LAN deployment (docs/deploy.md) to stdout:
#   deploy/lan/make-profile.sh SERVER_IP:PORT NODE_IP > /etc/agdds/profile.xml
#   deploy/lan/make-profile.sh --peers IP[,IP...] NODE_IP > /etc/agdds/profile.xml
# SERVER_IP:PORT: where `fastdds discovery -i 0 -l SERVER_IP -p PORT` listens (discovery through
# that server); --peers: no server, discovery by unicast to every listed host (the secured
# deployment: Fast DDS 2.9 cannot pass secured discovery through a server). NODE_IP: this host's
# address on the LAN (its DDS traffic uses that interface only).
set -euo pipefail
usage() { echo "usage: $0 SERVER_IP:PORT NODE_IP | $0 --peers IP[,IP...] NODE_IP" >&2; exit 2; }
ip_re='^([0-9]{1,3}\.){3}[0-9]{1,3}$'
template="$(dirname "$0")/agdds-lan-client.xml.in"
if [ "${1:-}" = "--peers" ]; then
  [ $# -eq 3 ] || usage
  node=$3 peers=""
  IFS=, read -r -a list <<< "$2"
  [ ${#list[@]} -gt 0 ] || usage
  for p in "${list[@]}"; do
    [[ $p =~ $ip_re ]] || { echo "$0: peer '$p' is not an IPv4 address" >&2; exit 2; }
    peers="$peers            <locator><udpv4><address>$p</address></udpv4></locator>\n"
  done
  [[ $node =~ $ip_re ]] || { echo "$0: '$node' is not an IPv4 address" >&2; exit 2; }
  sed -e '/@SERVER_BEGIN@/,/@SERVER_END@/d' -e "s/@NODE_IP@/$node/g" \
      -e "s|^<!-- @PEERS@ -->\$|          <initialPeersList>\n$peers          </initialPeersList>|" "$template"
  exit 0
fi
[ $# -eq 2 ] || usage
server=$1 node=$2
[[ $server == *:* ]] || usage
server_ip=${server%:*} server_port=${server##*:}
[[ $server_ip =~ $ip_re ]] || { echo "$0: '$server_ip' is not an IPv4 address" >&2; exit 2; }
[[ $node =~ $ip_re ]] || { echo "$0: '$node' is not an IPv4 address" >&2; exit 2; }
[[ $server_port =~ ^[0-9]+$ ]] && [ "$server_port" -ge 1 ] && [ "$server_port" -le 65535 ] \
  || { echo "$0: '$server_port' is not a UDP port" >&2; exit 2; }
sed -e '/@SERVER_BEGIN@\|@SERVER_END@\|@PEERS@/d' \
    -e "s/@SERVER_IP@/$server_ip/g" -e "s/@SERVER_PORT@/$server_port/g" -e "s/@NODE_IP@/$node/g" "$template"
