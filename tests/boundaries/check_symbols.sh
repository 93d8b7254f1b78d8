#!/usr/bin/env bash
# Process boundary on a linked executable's symbols:
#   check_symbols.sh NM BINARY REQUIRED_REGEX FORBIDDEN_REGEX
# Fails when a defined symbol (demangled) matches FORBIDDEN_REGEX, e.g. plant
# code (kairos::dynamics::, kairos::world::) in kairos-agent. REQUIRED_REGEX
# must match too (the code the process is for), so that a stripped binary or
# a broken nm cannot pass.
set -euo pipefail
nm_tool=$1 bin=$2 required=$3 forbidden=$4
syms=$("$nm_tool" -C --defined-only "$bin") || { echo "FAIL: $nm_tool could not read $bin"; exit 1; }
n_required=$(grep -cE "$required" <<<"$syms" || true)
if [ "$n_required" -eq 0 ]; then
  echo "FAIL: $bin defines no symbol matching '$required' (stripped, or not the expected executable?)"
  exit 1
fi
if bad=$(grep -E "$forbidden" <<<"$syms"); then
  echo "FAIL: $bin defines $(wc -l <<<"$bad") symbol(s) matching '$forbidden', which belong to another process:"
  head -n 10 <<<"$bad"
  echo "(find the link that brings them in: the scenario views in scenario/CMakeLists.txt)"
  exit 1
fi
echo "ok: $bin: $n_required symbol(s) matching '$required', none matching '$forbidden'"
