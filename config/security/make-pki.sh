#!/usr/bin/env bash
# make-pki.sh: the DDS Security material of one hppm deployment, made with openssl.
#
#   config/security/make-pki.sh --out DIR [--domains SPEC] [--days N] [--org NAME]
#                               [--throwaway] ROLE:NAME [ROLE:NAME ...]
#
#   ROLE     server | planner-client | map-operator  (role-<ROLE>.xml next to this script)
#   NAME     identity name, [A-Za-z0-9._-]{1,64}: the certificate's CN and the folder name
#   SPEC     DDS domain ids the grants allow: "N" or "MIN-MAX" (default 0)
#   N        validity of certificates and grants in days (default 365)
#   NAME     organisation (O=) of every subject (default hppm)
#   --throwaway  marks DIR as test material (THROW-AWAY-TEST-MATERIAL.txt); the tests use it
#
# Creates, or completes (existing CAs and identities are kept, so the script can add
# identities to a deployment later):
#   DIR/identity_ca.pem        identity CA certificate           (public: every participant)
#   DIR/permissions_ca.pem     permissions CA certificate        (public: every participant)
#   DIR/governance.p7s         governance.xml signed by the permissions CA (public)
#   DIR/ca/*.key               the two CA private keys: SECRET, keep them offline; they are
#                              only needed to add identities
#   DIR/identities/NAME/cert.pem         identity certificate, signed by the identity CA
#   DIR/identities/NAME/key.pem          its private key: SECRET, only for that participant
#   DIR/identities/NAME/permissions.p7s  its grant (role-ROLE.xml), signed by the permissions CA
#   DIR/identities/NAME/role             the role name
# Keys are EC prime256v1, mode 0600. Nothing here is ever committed: generate it per
# deployment (or, in tests, per test run). Use it with config/security/cyclonedds-secure.xml
# (HPPM_SECURITY_DIR=DIR, HPPM_IDENTITY=NAME) or hppmd.json's "security" section.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
out=""
domains="0"
days=365
org="hppm"
throwaway=0
specs=()

usage() {
  sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'
  exit "${1:-2}"
}
die() {
  echo "make-pki.sh: error: $*" >&2
  exit 2
}

while (($#)); do
  case "$1" in
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --domains) domains=${2:?--domains needs N or MIN-MAX}; shift 2 ;;
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --org) org=${2:?--org needs a name}; shift 2 ;;
    --throwaway) throwaway=1; shift ;;
    -h|--help) usage 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) specs+=("$1"); shift ;;
  esac
done
[[ -n "$out" ]] || die "--out DIR is required"
[[ "$days" =~ ^[1-9][0-9]{0,4}$ ]] || die "--days: must be an integer in [1, 99999] (got '$days')"
[[ "$org" =~ ^[A-Za-z0-9._\ -]{1,64}$ ]] || die "--org: letters, digits, '._ -', at most 64 (got '$org')"
if [[ "$domains" =~ ^([0-9]{1,3})$ ]]; then
  dmin=${BASH_REMATCH[1]}; dmax=$dmin
elif [[ "$domains" =~ ^([0-9]{1,3})-([0-9]{1,3})$ ]]; then
  dmin=${BASH_REMATCH[1]}; dmax=${BASH_REMATCH[2]}
else
  die "--domains: N or MIN-MAX (got '$domains')"
fi
((10#$dmin <= 10#$dmax && 10#$dmax <= 230)) || die "--domains: ids in [0, 230] (the most Cyclone's access control accepts), MIN <= MAX (got '$domains')"
dmin=$((10#$dmin)); dmax=$((10#$dmax))
command -v openssl >/dev/null || die "openssl not found (Debian package openssl)"

mkdir -p "$out/ca" "$out/identities"
chmod 700 "$out/ca"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# ---- the two CAs -------------------------------------------------------------------------
make_ca() {  # make_ca NAME "Common Name"
  local name=$1 cn=$2
  [[ -f "$out/ca/$name.key" && -f "$out/$name.pem" ]] && return 0
  (umask 077 && openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/$name.key")
  openssl req -new -x509 -sha256 -key "$out/ca/$name.key" -days "$days" \
    -subj "/O=$org/CN=$cn" \
    -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$out/$name.pem" 2>/dev/null
  echo "make-pki.sh: created $name ($out/$name.pem)"
}
make_ca identity_ca "$org identity CA"
make_ca permissions_ca "$org permissions CA"

sign() {  # sign IN OUT: S/MIME signature by the permissions CA, as DDS Security expects
  openssl smime -sign -text -in "$1" -out "$2" \
    -signer "$out/permissions_ca.pem" -inkey "$out/ca/permissions_ca.key"
}

if [[ ! -f "$out/governance.p7s" ]]; then
  sign "$here/governance.xml" "$out/governance.p7s"
  echo "make-pki.sh: signed governance ($out/governance.p7s)"
fi

# ---- identities --------------------------------------------------------------------------
not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

for spec in "${specs[@]}"; do
  [[ "$spec" == *:* ]] || die "'$spec': give ROLE:NAME"
  role=${spec%%:*}
  name=${spec#*:}
  [[ -f "$here/role-$role.xml" ]] || die "'$spec': unknown role '$role' (server, planner-client, map-operator)"
  [[ "$name" =~ ^[A-Za-z0-9._-]{1,64}$ && "$name" != .* ]] || die "'$spec': name must be [A-Za-z0-9._-]{1,64}, not starting with '.'"
  dir="$out/identities/$name"
  if [[ -f "$dir/cert.pem" ]]; then
    have=$(cat "$dir/role" 2>/dev/null || echo "?")
    [[ "$have" == "$role" ]] || die "identity '$name' exists with role '$have' (asked: '$role')"
    echo "make-pki.sh: identity '$name' ($role) exists, kept"
    continue
  fi
  mkdir -p "$dir"
  (umask 077 && openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem")
  openssl req -new -sha256 -key "$dir/key.pem" -subj "/O=$org/OU=$role/CN=$name" \
    -out "$tmp/$name.csr" 2>/dev/null
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' \
    >"$tmp/ext.cnf"
  openssl x509 -req -sha256 -in "$tmp/$name.csr" -CA "$out/identity_ca.pem" \
    -CAkey "$out/ca/identity_ca.key" -set_serial "0x$(openssl rand -hex 16)" -days "$days" \
    -extfile "$tmp/ext.cnf" -out "$dir/cert.pem" 2>/dev/null
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<!-- hppm grant for '$name', role $role, made by make-pki.sh on $not_before UTC -->"
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    echo "    <grant name=\"hppm-$role-$name\">"
    echo "      <subject_name>$subject</subject_name>"
    echo "      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>"
    echo '      <allow_rule>'
    echo "        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>"
    sed '/<!--/,/-->/d' "$here/role-$role.xml" | sed 's/^/        /'
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } >"$tmp/$name.permissions.xml"
  sign "$tmp/$name.permissions.xml" "$dir/permissions.p7s"
  echo "$role" >"$dir/role"
  echo "make-pki.sh: created identity '$name' ($role, $subject, domains $dmin-$dmax)"
done

if ((throwaway)); then
  cat >"$out/THROW-AWAY-TEST-MATERIAL.txt" <<EOF
THROW-AWAY TEST MATERIAL, generated by make-pki.sh on $not_before UTC for a test run.
These keys protect nothing: never use them outside the test that made them, never commit them.
EOF
fi
