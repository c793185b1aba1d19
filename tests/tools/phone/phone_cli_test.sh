#!/bin/sh
# phone_cli_test.sh VIEW PACK SM WORK: puppet-view's phone options as a command line:
# usage errors exit 2, a bad address / certificate / page folder exits 1 with a message
# naming it, --help documents the options, a run writes its files atomically.
view="$1"; pack="$2"; sm="$3"; work="$4"
rm -rf "$work"; mkdir -p "$work"
export XDG_CONFIG_HOME="$work/config"
fail=0
expect() { # expect CODE PATTERN DESCRIPTION -- command...
  code="$1"; pat="$2"; what="$3"; shift 4
  "$@" >"$work/out.txt" 2>"$work/err.txt"; got=$?
  if [ "$got" -ne "$code" ]; then echo "FAIL: $what: exit $got, expected $code"; cat "$work/err.txt"; fail=1
  elif [ -n "$pat" ] && ! grep -q -- "$pat" "$work/err.txt" "$work/out.txt"; then echo "FAIL: $what: no '$pat'"; cat "$work/err.txt"; fail=1
  else echo "ok: $what"; fi
}
expect 0 "--phone-seconds" "--help documents the phone" -- "$view" --help
expect 2 "need --phone" "--listen without --phone" -- "$view" "$pack" --sm "$sm" --listen 127.0.0.1:0
expect 2 "needs --sm" "--phone without --sm" -- "$view" "$pack" --phone --phone-seconds 1
expect 2 "--controllers" "--controllers 0" -- "$view" "$pack" --sm "$sm" --phone --controllers 0
expect 2 "--phone-seconds" "--phone-seconds -1" -- "$view" "$pack" --sm "$sm" --phone --phone-seconds -1
expect 2 "takes no --trace" "--phone with --trace" -- "$view" "$pack" --sm "$sm" --phone --trace x.trace
expect 1 "IPv4" "--listen with a host name" -- "$view" "$pack" --sm "$sm" --phone --listen example.org:1 --phone-seconds 1
expect 1 "65535" "--listen with a bad port" -- "$view" "$pack" --sm "$sm" --phone --listen 127.0.0.1:99999 --phone-seconds 1
expect 1 "go together" "--cert without --key" -- "$view" "$pack" --sm "$sm" --phone --cert "$work/none.pem" --phone-seconds 1
expect 1 "none.pem" "--cert/--key missing" -- "$view" "$pack" --sm "$sm" --phone --cert "$work/none.pem" --key "$work/none.pem" --phone-seconds 1
expect 1 "nodir" "--web missing" -- "$view" "$pack" --sm "$sm" --phone --web "$work/nodir" --phone-seconds 1
[ ! -e "$work/config/puppetphone" ] || { echo "FAIL: a failed start left a certificate folder"; fail=1; }
# a short run: certificate generated once, then reused; frames and stats written
expect 0 "generated a self-signed" "first run generates the certificate" -- "$view" "$pack" --sm "$sm" --phone --listen 127.0.0.1:0 \
  --phone-seconds 0.3 --phone-frames "$work/f.jsonl" --phone-stats "$work/s.json" --no-qr
grep -q "phone-counters: {" "$work/out.txt" || { echo "FAIL: no counters on stdout"; fail=1; }
[ -s "$work/f.jsonl" ] && [ ! -e "$work/f.jsonl.part" ] && grep -q '"poses":0' "$work/s.json" && echo "ok: frames and stats" || { echo "FAIL: frames/stats"; fail=1; }
openssl x509 -in "$work/config/puppetphone/puppetphone-cert.pem" -noout -ext subjectAltName 2>/dev/null | grep -q "127.0.0.1" \
  && echo "ok: the certificate names 127.0.0.1" || { echo "FAIL: certificate SAN"; fail=1; }
sum1=$(cksum < "$work/config/puppetphone/puppetphone-cert.pem")
expect 0 "phone: open https://127.0.0.1:" "second run" -- "$view" "$pack" --sm "$sm" --phone --listen 127.0.0.1:0 --phone-seconds 0.2 --no-qr
grep -q "generated" "$work/out.txt" && { echo "FAIL: the certificate was generated again"; fail=1; }
[ "$sum1" = "$(cksum < "$work/config/puppetphone/puppetphone-cert.pem")" ] && echo "ok: certificate reused" || { echo "FAIL: certificate changed"; fail=1; }
# the QR code: half-block art on stdout
"$view" "$pack" --sm "$sm" --phone --listen 127.0.0.1:0 --phone-seconds 0.2 > "$work/qr.txt" 2>&1
[ "$(grep -c '█' "$work/qr.txt")" -ge 10 ] && echo "ok: QR code printed" || { echo "FAIL: no QR code"; fail=1; }
exit $fail
