#!/bin/bash
# hdrive security init: the files, their modes, the permissions by role (from kTopics' writers),
# signatures that verify, and no silent overwrite on a second run.
source "$(dirname "$0")/lib.sh"
set -e
init_dir --encrypt
for f in identity_ca.pem permissions_ca.pem governance.p7s ca/identity_ca_key.pem ca/permissions_ca_key.pem \
         servo/cert.pem servo/key.pem servo/permissions.p7s operator/key.pem viewer/permissions.p7s; do
  [ -f "$SEC/$f" ] || fail "missing $SEC/$f"
done
[ "$(stat -c %a "$SEC/servo/key.pem")" = 600 ] || fail "servo/key.pem is not mode 0600"
[ "$(stat -c %a "$SEC/ca/identity_ca_key.pem")" = 600 ] || fail "the CA key is not mode 0600"
grep -q "$SEC/servo/key.pem" "$WORK_DIR/init.out" || fail "init does not say where the private keys are"
openssl verify -x509_strict -CAfile "$SEC/identity_ca.pem" "$SEC/servo/cert.pem" > /dev/null || fail "servo cert does not verify"
for d in governance servo/permissions operator/permissions; do
  openssl smime -verify -in "$SEC/$d.p7s" -CAfile "$SEC/permissions_ca.pem" -out /dev/null 2> /dev/null || fail "$d.p7s does not verify"
done
grep -q "<data_protection_kind>ENCRYPT</data_protection_kind>" "$SEC/governance.xml" || fail "--encrypt: data not encrypted"
grep -q "<allow_unauthenticated_participants>false</allow_unauthenticated_participants>" "$SEC/governance.xml" || fail "unauthenticated allowed"
# publish sections by role (the subject is the certificate's)
pub() { sed -n 's|.*<publish><topics>\(.*\)</topics>.*</publish>.*|\1|p' "$SEC/$1/permissions.xml"; }
pub servo | grep -q "<topic>hdrive/current_command</topic>" || fail "servo may not publish current_command"
pub sim | grep -q "hdrive/current_command" && fail "sim may publish current_command"
pub sim | grep -q "<topic>hdrive/measured_state</topic>" || fail "sim may not publish measured_state"
pub servo | grep -q "hdrive/measured_state" && fail "servo may publish measured_state"
pub operator | grep -q "<topic>hdrive/operator_command</topic>" || fail "operator may not publish operator_command"
pub logger | grep -q "hdrive/operator_command" && fail "logger may publish operator_command"
pub logger | grep -q "<topic>hdrive/status</topic>" || fail "a service may not publish status"
grep -q "<publish>" "$SEC/viewer/permissions.xml" && fail "viewer may publish"
grep -q "<subscribe><topics>.*<topic>hdrive/telemetry</topic>" "$SEC/viewer/permissions.xml" || fail "viewer may not read telemetry"
grep -q "<subject_name>CN=servo</subject_name>" "$SEC/servo/permissions.xml" || fail "servo subject_name"
# a second run refuses, naming a file, and changes nothing
before=$(md5sum "$SEC/servo/key.pem")
set +e; "$HDRIVE" security init "$SEC" --services sim,servo,logger --tools operator,viewer > "$WORK_DIR/again.out" 2>&1; rc=$?; set -e
[ $rc -eq 1 ] || fail "second init: exit $rc, expected 1"
expect again "$SEC/ca/identity_ca_key.pem exists .*refusing to overwrite.*--force"
[ "$before" = "$(md5sum "$SEC/servo/key.pem")" ] || fail "second init changed servo/key.pem"
"$HDRIVE" security init "$SEC" --services sim,servo,logger --tools operator,viewer --force > "$WORK_DIR/force.out" 2>&1 || fail "--force failed"
[ "$before" != "$(md5sum "$SEC/servo/key.pem")" ] || fail "--force did not replace servo/key.pem"
echo PASS
