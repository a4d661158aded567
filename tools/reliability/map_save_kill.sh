#!/usr/bin/env bash
# The 200 interrupted map saves of issue 12 (item 5), outside CI (about 100 s on the 2-core
# development machine): builds vkloco-map-save-kill in the release tree and runs it; its
# figures go in the README's "Reliability" section. Extra arguments go to the program
# (e.g. --saves 1000 --seed 7). A short run of it is the ctest reliability.MapSaveKill.
set -euo pipefail
cd "$(dirname "$0")/../.."
cmake --build --preset release -j1 --target vkloco-map-save-kill >/dev/null
folder=$(mktemp -d "${TMPDIR:-/tmp}/vkloco_map_save_kill.XXXXXX")
trap 'rm -rf "$folder"' EXIT
build/release/tools/reliability/vkloco-map-save-kill --saves 200 --folder "$folder/map" "$@"
