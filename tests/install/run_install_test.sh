#!/usr/bin/env bash
# Installs the build tree to a temporary prefix and uses it as a newcomer would:
#   run_install_test.sh CMAKE CXX_COMPILER SOURCE_DIR BUILD_DIR CONSUMER_SOURCE_DIR DOMAIN
#  1. the layout (executables, plugins, data, headers, package files) is there
#     and no installed binary names the source or the build tree;
#  2. a project outside kairos builds against find_package(kairos) and runs one
#     step of kairos::control (consumer/);
#  3. the installed `kairos run --inprocess` of a shipped scenario succeeds from
#     another directory, with the plot script found under share/kairos;
#  4. the installed kairos-dds-probe loads each installed DDS plugin and takes
#     back its own sample (a topic of its own, so a shared domain cannot interfere).
# Nothing may come from the build tree: the lookup overrides are unset.
set -euo pipefail
cmake=$1 cxx=$2 source=$3 build=$4 consumer_src=$5 domain=$6
tmp=$(mktemp -d "${TMPDIR:-/tmp}/kairos-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
unset KAIROS_DDS_PLUGIN_DIR KAIROS_PLOT_SCRIPT KAIROS_PYTHON KAIROS_DDS
fail() { echo "FAIL: $*"; exit 1; }

echo "== cmake --install $build --prefix $prefix"
"$cmake" --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "install"; }

echo "== layout"
for f in bin/kairos bin/kairos-sim bin/kairos-agent bin/kairos-planner bin/kairos-record bin/kairos-foxglove bin/kairos-dds-probe \
         share/kairos/plot_run.py share/kairos/scenarios/catch.yaml include/kairos/control/controller.hpp \
         include/kairos/core/state.hpp include/kairos/plan/mission.hpp include/kairos/dynamics/airframe.hpp; do
  [ -e "$prefix/$f" ] || fail "$f not installed"
done
config=$(find "$prefix" -path '*/cmake/kairos/kairosConfig.cmake' | head -n 1)
[ -n "$config" ] || fail "kairosConfig.cmake not installed"
for f in kairosConfigVersion.cmake kairosTargets.cmake; do
  [ -e "$(dirname "$config")/$f" ] || fail "$f not installed next to kairosConfig.cmake"
done
plugin_dir=$(dirname "$(find "$prefix" -name 'libkairos-dds-*.so' | head -n 1)")
[ -d "$plugin_dir" ] && [ "$(basename "$plugin_dir")" = kairos ] || fail "no DDS plugin installed under <libdir>/kairos"
for tree in "$source" "$build"; do
  if named=$(grep -l -F "$tree" "$prefix"/bin/* "$plugin_dir"/*.so); then
    fail "installed binaries have the path $tree compiled in: $named"
  fi
done

echo "== consumer: find_package(kairos), kairos::control"
"$cmake" -S "$consumer_src" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=Release >"$tmp/consumer.log" 2>&1 || { cat "$tmp/consumer.log"; fail "consumer configure"; }
"$cmake" --build "$tmp/consumer" >>"$tmp/consumer.log" 2>&1 || { cat "$tmp/consumer.log"; fail "consumer build"; }
"$tmp/consumer/consumer" || fail "consumer run"

echo "== installed kairos run --inprocess, from another directory"
mkdir -p "$tmp/elsewhere"
scenario=$prefix/share/kairos/scenarios/catch.yaml
(cd "$tmp/elsewhere" && "$prefix/bin/kairos" run --inprocess "$scenario" --out run) >"$tmp/run.log" 2>&1 ||
  { cat "$tmp/run.log"; fail "kairos run --inprocess $scenario"; }
cat "$tmp/run.log"
for f in metrics.json trajectory.csv plot.png; do
  [ -s "$tmp/elsewhere/run/$f" ] || { cat "$tmp/run.log"; fail "run/$f not written (plot.png: share/kairos/plot_run.py not found?)"; }
done

echo "== installed kairos-dds-probe loads each installed plugin"
for so in "$plugin_dir"/libkairos-dds-*.so; do
  vendor=$(basename "$so" .so)
  vendor=${vendor#libkairos-dds-}
  "$prefix/bin/kairos-dds-probe" --dds "$vendor" --domain "$domain" --role discover --peers 1 \
    --topic "kairos/install/$$/$vendor" --timeout-ms 20000 || fail "kairos-dds-probe --dds $vendor (plugin $so)"
done
echo "ok: $prefix"
