#!/bin/bash
# Bad configuration gives a clear error (file, key, problem) and exit code 2.
source "$(dirname "$0")/lib.sh"
# check NAME PATTERN ARGS...: the probe must exit 2 and print PATTERN on stderr.
check() {
  local name=$1 pattern=$2; shift 2
  set +e; timeout 20 "$PROBE" "$@" --role pub --count 1 > "$WORK_DIR/$name.out" 2>&1; local rc=$?; set -e
  [ $rc -eq 2 ] || fail "$name: exit code $rc, expected 2"
  grep -Fq -- "$pattern" "$WORK_DIR/$name.out" || fail "$name: expected message containing '$pattern'"
}
set -e
Y="$WORK_DIR"
printf 'transport:\n  domian: 3\n' > "$Y/unknown.yaml"
check unknown_key "$Y/unknown.yaml: transport.domian: unknown key (line 2)" --transport-config "$Y/unknown.yaml"
printf 'transport:\n  domain: seven\n' > "$Y/type.yaml"
check wrong_type "$Y/type.yaml: transport.domain: expected a domain id 0..232, got 'seven'" --transport-config "$Y/type.yaml"
printf 'transport:\n  multicast: maybe\n' > "$Y/bool.yaml"
check wrong_bool "$Y/bool.yaml: transport.multicast: expected true|false, got 'maybe' (line 2)" --transport-config "$Y/bool.yaml"
printf 'transport:\n  qos:\n    supervision_deadline: [1]\n' > "$Y/qos.yaml"
check wrong_qos "$Y/qos.yaml: transport.qos.supervision_deadline: expected seconds, got a list" --transport-config "$Y/qos.yaml"
printf 'other: 1\n' > "$Y/nosection.yaml"
check no_section "$Y/nosection.yaml: transport: missing section 'transport:'" --transport-config "$Y/nosection.yaml"
check missing_file "$Y/absent.yaml: (file): cannot open file" --transport-config "$Y/absent.yaml"
check bad_flag "hdrive-transport-probe: option '--shm': expected on|off|auto, got 'sometimes'" --shm sometimes
HDRIVE_DOMAIN=999 check bad_env "environment: HDRIVE_DOMAIN: expected a domain id 0..232, got '999'"
echo PASS
