#!/bin/bash
# A secured participant refuses, before the middleware sees them, an expired certificate, one
# signed by another CA, a missing key and a permissions document signed by another CA: exit 2
# with a message naming the file (both vendors; domain 227, nothing is ever sent).
source "$(dirname "$0")/lib.sh"
set -e
init_dir
OTHER="$WORK_DIR/other"
mkdir -p "$OTHER"
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$OTHER/ca_key.pem" 2> /dev/null
openssl req -new -x509 -key "$OTHER/ca_key.pem" -subj "/CN=another CA" -days 2 -addext "basicConstraints=critical,CA:TRUE" \
  -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" -out "$OTHER/ca.pem" 2> /dev/null
# check NAME VENDOR PATTERN...: the servo identity's probe exits 2 and prints every PATTERN.
check() {
  local name=$1 vendor=$2; shift 2
  set +e; timeout 20 "$PROBE" --role pub --topic current_command --count 1 --match-timeout 1 \
    --transport-config "$(secured "$vendor" 227 servo)" > "$WORK_DIR/$name.out" 2>&1; local rc=$?; set -e
  [ $rc -eq 2 ] || fail "$name ($vendor): exit code $rc, expected 2"
  for p in "$@"; do grep -Fq -- "$p" "$WORK_DIR/$name.out" || fail "$name ($vendor): expected '$p'"; done
}
cp "$SEC/servo/cert.pem" "$WORK_DIR/good_cert.pem"
# 1. signed by another CA
openssl req -new -key "$SEC/servo/key.pem" -subj "/CN=servo" -out "$WORK_DIR/servo.csr"
printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$WORK_DIR/ext.cnf"
openssl x509 -req -in "$WORK_DIR/servo.csr" -CA "$OTHER/ca.pem" -CAkey "$OTHER/ca_key.pem" -set_serial 7 -days 2 \
  -extfile "$WORK_DIR/ext.cnf" -out "$SEC/servo/cert.pem" 2> /dev/null
for v in cyclonedds fastdds; do
  check other_ca $v "identity certificate $SEC/servo/cert.pem does not verify against the identity CA $SEC/identity_ca.pem" \
    "unable to get local issuer certificate"
done
# 2. expired: signed by the right CA, valid in 2020 only (openssl ca can back-date)
mkdir -p "$WORK_DIR/ca_db" && : > "$WORK_DIR/ca_db/index.txt" && echo 01 > "$WORK_DIR/ca_db/serial"
cat > "$WORK_DIR/ca.cnf" <<CNF
[ca]
default_ca = lab
[lab]
database = $WORK_DIR/ca_db/index.txt
new_certs_dir = $WORK_DIR/ca_db
serial = $WORK_DIR/ca_db/serial
default_md = sha256
policy = any
x509_extensions = ee
[any]
commonName = supplied
[ee]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
CNF
openssl ca -batch -notext -config "$WORK_DIR/ca.cnf" -cert "$SEC/identity_ca.pem" -keyfile "$SEC/ca/identity_ca_key.pem" \
  -startdate 20200101000000Z -enddate 20200102000000Z -in "$WORK_DIR/servo.csr" -out "$SEC/servo/cert.pem" > /dev/null 2>&1 \
  || fail "could not make the expired certificate"
for v in cyclonedds fastdds; do
  check expired $v "identity certificate $SEC/servo/cert.pem does not verify" "certificate has expired"
done
# 3. missing private key
cp "$WORK_DIR/good_cert.pem" "$SEC/servo/cert.pem"
mv "$SEC/servo/key.pem" "$WORK_DIR/key.pem"
for v in cyclonedds fastdds; do check missing_key $v "private key $SEC/servo/key.pem does not exist"; done
mv "$WORK_DIR/key.pem" "$SEC/servo/key.pem"
# 4. permissions signed by another CA
openssl smime -sign -text -in "$SEC/servo/permissions.xml" -out "$SEC/servo/permissions.p7s" -signer "$OTHER/ca.pem" -inkey "$OTHER/ca_key.pem"
for v in cyclonedds fastdds; do
  check other_signer $v "$SEC/servo/permissions.p7s is not signed by the permissions CA $SEC/permissions_ca.pem"
done
echo PASS
