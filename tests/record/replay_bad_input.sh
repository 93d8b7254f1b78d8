#!/bin/sh
# replay_bad_input.sh KAIROS GOOD.mcap WORKDIR
# kairos replay refuses bad input before touching DDS: exit 3 and one line on
# stderr naming the problem, for a missing file, a file that is not MCAP, one
# cut short, one with a flipped byte, and bad options.
set -u
kairos=$1 good=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 2
size=$(wc -c < "$good")
head -c $((size / 2)) "$good" > "$work/cut.mcap"
cp "$good" "$work/flipped.mcap"
# XOR one byte in the middle with 0x01 (dd writes the changed byte back in place).
byte=$(od -An -tu1 -j $((size / 3)) -N1 "$good" | tr -d ' ')
printf "\\$(printf '%03o' $((byte ^ 1)))" | dd of="$work/flipped.mcap" bs=1 seek=$((size / 3)) conv=notrunc 2>/dev/null
echo "not an mcap file" > "$work/text.mcap"
fails=0
# expect PATTERN ARGS...: exit 3 and exactly one stderr line containing PATTERN.
expect() {
  pattern=$1
  shift
  "$kairos" replay "$@" > "$work/out" 2> "$work/err"
  rc=$?
  lines=$(wc -l < "$work/err")
  if [ "$rc" -ne 3 ] || [ "$lines" -ne 1 ] || ! grep -q -- "$pattern" "$work/err"; then
    echo "FAIL: kairos replay $*: exit $rc, $lines stderr lines, expected 3 and one line with '$pattern':"
    cat "$work/err"
    fails=$((fails + 1))
  else
    echo "ok: kairos replay $*: $(cat "$work/err")"
  fi
}
expect "cannot open" "$work/missing.mcap" --domain 1
expect "no MCAP magic" "$work/text.mcap" --domain 1
expect "cut short" "$work/cut.mcap" --domain 1
expect "damaged" "$work/flipped.mcap" --domain 1
expect "domain" "$good"
expect "domain" "$good" --domain 300
expect "rate" "$good" --domain 1 --rate 0
expect "rate" "$good" --domain 1 --rate nan
expect "max-gap-s" "$good" --domain 1 --max-gap-s -1
expect "DDS vendor" "$good" --domain 1 --dds nosuch
expect "needs --identity" "$good" --domain 1 --secure "$work/no-such-dir"
expect "is for --secure" "$good" --domain 1 --identity sim
expect "kairos security init" "$good" --domain 1 --secure "$work/no-such-dir" --identity sim
exit $((fails != 0))
