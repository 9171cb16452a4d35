#!/usr/bin/env bash
# A bad `ecodrive run` option: non-zero exit and an error that says EXPECTED.
#   run_option_error.sh ECODRIVE EXPECTED [run args...]
exe=$1 expected=$2
shift 2
out=$("$exe" run "$@" 2>&1)
rc=$?
echo "$out"
if ((rc == 0)); then echo "FAIL: exit status 0, expected non-zero"; exit 1; fi
if ! grep -qF -- "$expected" <<< "$out"; then echo "FAIL: the error does not say '$expected'"; exit 1; fi
echo "OK: exit $rc, error says '$expected'"
