#!/usr/bin/env bash
# Makes what DDS Security needs for ActiveGrasp-DDS (openssl from Debian), in OUT_DIR:
#   ca.key, ca.pem              one CA (ECDSA P-256) that is both the identity CA and the
#                               permissions CA: it signs every certificate and both documents
#   governance.xml, .p7s        the domain rule: only authenticated participants join, discovery,
#                               liveliness and every topic's metadata and data are encrypted,
#                               reading and writing a topic needs a grant (S/MIME signed)
#   <identity>/key.pem, cert.pem, permissions.xml, permissions.p7s, profile.xml
#                               one identity per role below: its key, certificate (CN=<identity>),
#                               signed grants (which topics it may publish and subscribe), and a
#                               participant profile for --dds-profile: the base profile (default
#                               deploy/profiles/loopback.xml) plus the security plugins' properties
# Usage: bash deploy/security/make-security.sh OUT_DIR [--base-profile FILE] [--ca CA_DIR]
#          [--identities ID,ID,...] [--install-dir PATH] [--days N] [--force]
#   --ca CA_DIR       sign with the CA made before in CA_DIR (ca.key, ca.pem, governance.p7s) instead
#                     of making one; OUT_DIR gets ca.pem and the governance, never ca.key: the folder
#                     for one host of a deployment (docs/deploy.md)
#   --identities      only these identities (default: every role)
#   --install-dir     where OUT_DIR will be on the host that uses it (the profiles name their files
#                     by this absolute path; default OUT_DIR itself)
#   --force           replace an OUT_DIR that holds another CA already (its identities are re-issued)
# The private keys are written mode 0600; keep OUT_DIR off shared disks. docs/deploy.md says how to
# hand each host only its own identities.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="" base="$here/../profiles/loopback.xml" days=3650 force=0 ca_dir="" only="" install=""
while [ $# -gt 0 ]; do
  case "$1" in
    --base-profile) base="$2"; shift 2 ;;
    --ca) ca_dir="$2"; shift 2 ;;
    --identities) only="$2"; shift 2 ;;
    --install-dir) install="$2"; shift 2 ;;
    --days) days="$2"; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    -*) echo "make-security: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) [ -z "$out" ] || { echo "make-security: one OUT_DIR only" >&2; exit 2; }; out="$1"; shift ;;
  esac
done
[ -n "$out" ] || { echo "usage: make-security.sh OUT_DIR [--base-profile FILE] [--ca CA_DIR] [--identities ID,...] [--install-dir PATH] [--days N] [--force]" >&2; exit 2; }
[ -f "$base" ] || { echo "make-security: base profile $base does not exist" >&2; exit 2; }
grep -q 'profile_name="agdds_participant"' "$base" || { echo "make-security: $base has no participant profile agdds_participant" >&2; exit 2; }
command -v openssl > /dev/null || { echo "make-security: openssl is not installed (apt-get install openssl)" >&2; exit 1; }
if [ -n "$ca_dir" ]; then
  for f in ca.key ca.pem governance.xml governance.p7s; do
    [ -f "$ca_dir/$f" ] || { echo "make-security: --ca $ca_dir has no $f (make the CA with make-security.sh $ca_dir first)" >&2; exit 2; }
  done
  ca_dir="$(cd "$ca_dir" && pwd)"
fi
replace_all=0  # OUT_DIR holds another CA: its identities would not authenticate with the new one
if [ -f "$out/ca.pem" ] && { [ -z "$ca_dir" ] || ! cmp -s "$out/ca.pem" "$ca_dir/ca.pem"; }; then
  [ $force -eq 1 ] || { echo "make-security: $out holds a CA already; --force replaces it (and every identity)" >&2; exit 1; }
  replace_all=1
fi
[ -z "$install" ] || [[ $install == /* ]] || { echo "make-security: --install-dir must be an absolute path" >&2; exit 2; }
mkdir -p "$out"
out="$(cd "$out" && pwd)"
at="${install:-$out}"  # the folder's path on the host that uses it
umask 077
org="ActiveGrasp-DDS"
set -f  # the topic patterns below hold '*': never expand them against files

# Role -> topics it may publish | topics it may subscribe (space separated patterns). Fast DDS
# matches them with fnmatch and FNM_PATHNAME: '*' stops at '/', so "every topic" is one pattern
# per depth of our names (ag/service/status ... ag/arm_sim/scene_reset/request).
all="ag/* ag/*/* ag/*/*/*"
# Every service publishes its status and command replies and reads lifecycle commands and the
# status topic (the duplicate check).
svc_pub="ag/service/status ag/service/command/reply"
svc_sub="ag/service/command/request ag/service/status"
declare -A PUB SUB
PUB[arm_sim]="$svc_pub ag/arm_sim/*/reply ag/arm_sim/rgbd ag/episode/scene"
SUB[arm_sim]="$svc_sub ag/arm_sim/*/request"
PUB[mapping]="$svc_pub ag/mapping/*"
SUB[mapping]="$svc_sub ag/arm_sim/rgbd ag/episode/scene"
PUB[inference]="$svc_pub ag/inference/sample/reply ag/inference/entropy_gradient"
SUB[inference]="$svc_sub ag/inference/sample/request ag/mapping/map ag/episode/scene"
PUB[view_selection]="$svc_pub ag/view_selection/select/reply"
SUB[view_selection]="$svc_sub ag/view_selection/select/request ag/mapping/* ag/inference/entropy_gradient ag/episode/scene ag/arm_sim/rgbd"
# The orchestrator sends every request and reports episodes; it reads everything.
PUB[orchestrator]="ag/*/request ag/*/*/request ag/episode/progress ag/episode/result ag/episode/command"
SUB[orchestrator]="$all"
# agdds_launch and agdds_status: lifecycle commands, and what they hear.
PUB[tools]="ag/service/command/request"
SUB[tools]="$all"
PUB[recorder]=""
SUB[recorder]="$all"
PUB[player]="$all"
SUB[player]="ag/service/status"
PUB[bench]="$svc_pub ag/bench/*"
SUB[bench]="$svc_sub ag/bench/*"
# Reads every topic, writes none: a dashboard, and the identity the tests try to publish with.
PUB[viewer]=""
SUB[viewer]="$all"
IDENTITIES=(arm_sim mapping inference view_selection orchestrator tools recorder player bench viewer)
if [ -n "$only" ]; then
  IFS=, read -r -a wanted <<< "$only"
  for id in "${wanted[@]}"; do
    [ -n "${SUB[$id]+set}" ] || { echo "make-security: unknown identity '$id' (the roles: ${IDENTITIES[*]})" >&2; exit 2; }
  done
  IDENTITIES=("${wanted[@]}")
fi

if [ $replace_all -eq 1 ]; then
  for id in "${!SUB[@]}"; do rm -rf "${out:?}/$id"; done
  rm -f "$out/ca.key"
fi
if [ -n "$ca_dir" ]; then
  ca_key="$ca_dir/ca.key"
  [ "$ca_dir" = "$out" ] || cp "$ca_dir/ca.pem" "$ca_dir/governance.xml" "$ca_dir/governance.p7s" "$out/"
else
  ca_key="$out/ca.key"
  openssl ecparam -name prime256v1 -genkey -noout -out "$ca_key" 2> /dev/null
  openssl req -x509 -new -key "$ca_key" -sha256 -days "$days" -subj "/O=$org/CN=$org CA" -out "$out/ca.pem"
fi

not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

topics_xml() {  # the <topic> elements of a space-separated list
  local t
  for t in $1; do printf '              <topic>%s</topic>\n' "$t"; done
}

if [ -z "$ca_dir" ]; then  # with --ca, the CA's governance was copied above
cat > "$out/governance.xml" <<GOV
<?xml version="1.0" encoding="UTF-8"?>
<!-- ActiveGrasp-DDS governance (deploy/security/make-security.sh): every domain. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
$(for expr in $all; do cat <<RULE
        <topic_rule>
          <topic_expression>$expr</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
RULE
done)
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
GOV
openssl smime -sign -text -in "$out/governance.xml" -out "$out/governance.p7s" -signer "$out/ca.pem" -inkey "$ca_key"
fi

for id in "${IDENTITIES[@]}"; do
  d="$out/$id"
  mkdir -p "$d"
  openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem" 2> /dev/null
  openssl req -new -key "$d/key.pem" -subj "/O=$org/CN=$id" -out "$d/cert.csr"
  openssl x509 -req -in "$d/cert.csr" -CA "$out/ca.pem" -CAkey "$ca_key" -CAserial "$out/ca.srl" -CAcreateserial \
    -days "$days" -sha256 -out "$d/cert.pem" 2> /dev/null
  rm -f "$d/cert.csr"
  {
    cat <<PERM
<?xml version="1.0" encoding="UTF-8"?>
<!-- Grants of identity $id (deploy/security/make-security.sh). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$id">
      <subject_name>CN=$id,O=$org</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
PERM
    if [ -n "${PUB[$id]}" ]; then
      printf '        <publish>\n          <topics>\n'; topics_xml "${PUB[$id]}"; printf '          </topics>\n        </publish>\n'
    fi
    if [ -n "${SUB[$id]}" ]; then
      printf '        <subscribe>\n          <topics>\n'; topics_xml "${SUB[$id]}"; printf '          </topics>\n        </subscribe>\n'
    fi
    cat <<PERM
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
PERM
  } > "$d/permissions.xml"
  openssl smime -sign -text -in "$d/permissions.xml" -out "$d/permissions.p7s" -signer "$out/ca.pem" -inkey "$ca_key"

  # The base profile with the security properties added to the participant's <rtps>.
  props="        <propertiesPolicy>\n          <properties>"
  for kv in \
    "dds.sec.auth.plugin=builtin.PKI-DH" \
    "dds.sec.auth.builtin.PKI-DH.identity_ca=file://$at/ca.pem" \
    "dds.sec.auth.builtin.PKI-DH.identity_certificate=file://$at/$id/cert.pem" \
    "dds.sec.auth.builtin.PKI-DH.private_key=file://$at/$id/key.pem" \
    "dds.sec.access.plugin=builtin.Access-Permissions" \
    "dds.sec.access.builtin.Access-Permissions.permissions_ca=file://$at/ca.pem" \
    "dds.sec.access.builtin.Access-Permissions.governance=file://$at/governance.p7s" \
    "dds.sec.access.builtin.Access-Permissions.permissions=file://$at/$id/permissions.p7s" \
    "dds.sec.crypto.plugin=builtin.AES-GCM-GMAC"; do
    props="$props\n            <property><name>${kv%%=*}</name><value>${kv#*=}</value></property>"
  done
  props="$props\n          </properties>\n        </propertiesPolicy>"
  awk -v props="$props" '
    /<participant profile_name="agdds_participant">/ { inpart = 1 }
    inpart && /<rtps>/ && !done { print; gsub(/\\n/, "\n", props); print props; done = 1; next }
    { print }' "$base" | sed "1a <!-- Security profile of identity $id (deploy/security/make-security.sh) over $(basename "$base"). -->" \
    > "$d/profile.xml"
  grep -q "dds.sec.crypto.plugin" "$d/profile.xml" || { echo "make-security: could not add the properties to $d/profile.xml" >&2; exit 1; }
done
set +f
chmod 0644 "$out/ca.pem" "$out"/governance.* "$out"/*/cert.pem "$out"/*/permissions.* "$out"/*/profile.xml
rm -f "$out/ca.srl"
made="CA, governance and"
[ -z "$ca_dir" ] || made="the CA and governance of $ca_dir and"
echo "make-security: $made ${#IDENTITIES[@]} identities (${IDENTITIES[*]}) in $out${install:+, profiles naming $install}"
echo "make-security: e.g. --dds-profile $at/${IDENTITIES[0]}/profile.xml"
