#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Makes a DDS Security directory for semapd and its clients with openssl
# only: a test CA (identity CA and permissions CA in one), the signed
# governance and, per identity, a certificate, a private key and a signed
# permissions document:
#   semapd     reads semap's update topics (pose, joints, gnss, batch,
#              command, ping, query/request) and rt/tf, rt/tf_static,
#              rt/joint_states, rt/fix;
#              writes the outputs (changes, facts, status, pong, query/reply)
#   publisher  writes the update topics and the ROS 2 topics; reads the
#              outputs
#   intruder   a certificate of the same CA whose permissions only allow
#              reading changes, facts and status: it may watch, never move
#              the world
# The governance admits authenticated participants only, checks every
# participant's permissions to join, checks read and write access on every
# topic and signs discovery, liveliness, RTPS messages, submessages and
# payloads. Documents are S/MIME signed (`openssl smime -sign -text`), as
# the DDS Security specification prescribes.
# Usage: scripts/make-security.sh DIR [--domain N] [--prefix P]
#   N: the DDS domain id the documents grant (default 0)
#   P: semap's topic prefix (default semap/, as semapd --topic-prefix)
# The CA's private key stays in DIR/ca_key.pem: a test CA, not a production
# one.
set -euo pipefail

usage() { echo "usage: $0 DIR [--domain N] [--prefix P]" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
dir=$1; shift
domain=0
prefix=semap/
while [[ $# -gt 0 ]]; do
  case "$1" in
    --domain) [[ $# -ge 2 ]] || usage; domain=$2; shift 2 ;;
    --prefix) [[ $# -ge 2 ]] || usage; prefix=$2; shift 2 ;;
    *) usage ;;
  esac
done
[[ "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ]] || { echo "$0: bad domain id '$domain'" >&2; exit 2; }
# Topic names go into XML and into fnmatch patterns: plain characters only.
[[ "$prefix" =~ ^[A-Za-z0-9_./-]*$ ]] || { echo "$0: prefix '$prefix' has characters other than A-Z a-z 0-9 _ . / -" >&2; exit 2; }
command -v openssl >/dev/null || { echo "$0: openssl not found" >&2; exit 1; }

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
umask 077

# --- CA --------------------------------------------------------------------
openssl req -x509 -newkey rsa:2048 -nodes -sha256 -days 3650 \
  -keyout "$dir/ca_key.pem" -out "$dir/identity_ca.pem" \
  -subj "/C=NL/O=semap/CN=semap test CA" 2>"$work/ca.log" \
  || { cat "$work/ca.log" >&2; exit 1; }
cp "$dir/identity_ca.pem" "$dir/permissions_ca.pem"

sign() {  # sign IN.xml OUT.p7s: S/MIME, clear text, by the permissions CA
  openssl smime -sign -text -in "$1" -out "$2" \
    -signer "$dir/permissions_ca.pem" -inkey "$dir/ca_key.pem"
}

# --- identities ------------------------------------------------------------
identity() {  # identity NAME: NAME_key.pem, NAME_cert.pem signed by the CA
  local name=$1
  openssl req -new -newkey rsa:2048 -nodes -sha256 \
    -keyout "$dir/${name}_key.pem" -out "$work/$name.csr" \
    -subj "/C=NL/O=semap/CN=$name" 2>"$work/$name.log" \
    || { cat "$work/$name.log" >&2; exit 1; }
  printf '%s\n' "basicConstraints = critical, CA:FALSE" \
    "keyUsage = critical, digitalSignature, keyEncipherment" >"$work/leaf.ext"
  openssl x509 -req -sha256 -days 3650 -in "$work/$name.csr" \
    -CA "$dir/identity_ca.pem" -CAkey "$dir/ca_key.pem" -CAcreateserial \
    -CAserial "$work/ca.srl" -extfile "$work/leaf.ext" \
    -out "$dir/${name}_cert.pem" 2>"$work/$name.log" \
    || { cat "$work/$name.log" >&2; exit 1; }
}

# The subject as Cyclone's access control reads it from the certificate
# (RFC 2253: CN=...,O=...,C=...).
subject() {
  openssl x509 -in "$dir/$1_cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//'
}

topics() {  # topics NAME...: <topic> elements
  local t
  for t in "$@"; do printf '            <topic>%s</topic>\n' "$t"; done
}

rule() {  # rule publish|subscribe NAME...: one criteria block
  local kind=$1; shift
  [[ $# -gt 0 ]] || return 0
  printf '        <%s>\n          <topics>\n' "$kind"
  topics "$@"
  printf '          </topics>\n          <partitions><partition>*</partition></partitions>\n        </%s>\n' "$kind"
}

# Validity: from a day ago (clock skew) for ten years.
not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%SZ)
not_after=$(date -u -d '+3650 days' +%Y-%m-%dT%H:%M:%SZ)

# permissions NAME "PUBLISH TOPICS" "SUBSCRIBE TOPICS": NAME_permissions.p7s
permissions() {
  local name=$1 pub=$2 sub=$3
  local -a pubs subs
  read -r -a pubs <<<"$pub"
  read -r -a subs <<<"$sub"
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${name}">
      <subject_name>$(subject "$name")</subject_name>
      <validity>
        <not_before>${not_before}</not_before>
        <not_after>${not_after}</not_after>
      </validity>
      <allow_rule>
        <domains><id>${domain}</id></domains>
EOF
    rule publish "${pubs[@]}"
    rule subscribe "${subs[@]}"
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$dir/${name}_permissions.xml"
  sign "$dir/${name}_permissions.xml" "$dir/${name}_permissions.p7s"
}

p=$prefix
updates="${p}pose ${p}joints ${p}gnss ${p}batch ${p}command ${p}ping ${p}query/request rt/tf rt/tf_static rt/joint_states rt/fix"
outputs="${p}changes ${p}facts ${p}status ${p}pong ${p}query/reply"

for name in semapd publisher intruder; do identity "$name"; done
permissions semapd "$outputs" "$updates"
permissions publisher "$updates" "$outputs"
permissions intruder "" "${p}changes ${p}facts ${p}status"

# --- governance ------------------------------------------------------------
cat >"$dir/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id>${domain}</id></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>SIGN</discovery_protection_kind>
      <liveliness_protection_kind>SIGN</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>SIGN</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign "$dir/governance.xml" "$dir/governance.p7s"

chmod 644 "$dir"/*.pem "$dir"/*.p7s "$dir"/*.xml
chmod 600 "$dir"/*_key.pem
echo "make-security: $dir (domain $domain, prefix $prefix): identities semapd, publisher, intruder" >&2
