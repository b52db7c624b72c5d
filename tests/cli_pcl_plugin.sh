#!/bin/sh
# The command line loads PCL only when a command needs it (runtime/perception/pcl_plugin.h):
# the executable links no PCL library, the plugin beside it renders and reads PCD files, and
# without a usable plugin a PCL command fails with one line that names the fix while the
# other commands still run.
# Usage: cli_pcl_plugin.sh VANTAGE PLUGIN WORLD.yaml
set -eu
v=$1
plugin=$2
world=$3
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

if ldd "$v" | grep -i 'libpcl\|libvtk'; then fail "the command line links PCL at start-up"; fi
ldd "$plugin" | grep -q 'libpcl_io' || fail "the plugin does not link PCL's I/O"
# Only the entry is exported (global symbols: upper-case types; clang's sanitizer builds leave
# a local one in the table too).
[ "$(nm -D --defined-only "$plugin" | awk '$2 ~ /^[A-Z]$/ {print $3}')" = vantage_pcl_plugin_api ] ||
  fail "the plugin exports more than its entry: $(nm -D --defined-only "$plugin" | head -5)"

# Through the plugin: a rendered frame written as PCD, read back and segmented.
"$v" render "$world" --pose 2.5,1.5,0 -o "$d/frame.pcd" > /dev/null
"$v" recognize "$d/frame.pcd" > "$d/recognized.json"
grep -q '"clusters"' "$d/recognized.json" || fail "recognize printed no clusters"
# A PCD file the plugin refuses: the plugin's own error, one line, exit code 1.
echo "not a cloud" > "$d/bad.pcd"
rc=0
"$v" recognize "$d/bad.pcd" 2> "$d/err.txt" || rc=$?
[ "$rc" = 1 ] || fail "a bad PCD exited with $rc"
grep -q 'bad.pcd: not a readable PCD file' "$d/err.txt" || fail "bad PCD: $(cat "$d/err.txt")"
[ "$(wc -l < "$d/err.txt")" = 1 ] || fail "bad PCD: more than one line"

# The executable alone: commands without PCL run; PCL commands say where the plugin was looked for.
mkdir "$d/alone"
cp "$v" "$d/alone/vantage"
"$d/alone/vantage" info "$world" > /dev/null
expect_refusal() {  # WHAT-GREP
  rc=0
  "$d/alone/vantage" recognize "$d/frame.pcd" > /dev/null 2> "$d/err.txt" || rc=$?
  [ "$rc" = 1 ] || fail "without a usable plugin recognize exited with $rc"
  [ "$(wc -l < "$d/err.txt")" = 1 ] || fail "more than one line: $(cat "$d/err.txt")"
  grep -q "$1" "$d/err.txt" || fail "expected '$1', got: $(cat "$d/err.txt")"
}
expect_refusal "reading PCD files needs vantage's PCL plugin (libvantage_pcl.so), which is not at $d/alone/libvantage_pcl.so"
echo "not a library" > "$d/alone/libvantage_pcl.so"
expect_refusal "PCL plugin $d/alone/libvantage_pcl.so, which does not load (.*): install PCL"
# A shared library that is not the plugin.
lib=$(ldd "$v" | awk '/libpng16/ {print $3}')
cp "$lib" "$d/alone/libvantage_pcl.so"
expect_refusal "libvantage_pcl.so is not this vantage's PCL plugin (no vantage_pcl_plugin_api)"
echo "ok"
