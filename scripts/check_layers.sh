#!/usr/bin/env bash
# The one-way rule of the layout (STYLE.md, issue 19): a folder includes only itself and the
# folders below it. Fails naming every include that points up or sideways.
#   core/                     the shared vocabulary
#   nodes/, hw/               perception steps; sensors (each sees core/ only)
#   planner/                  the closed-loop drive's local planner (core/ only)
#   engine/                   the flow graph and its options
#   robot/                    the composition: config files, simulated robot, recording, sinks
#   monitor/                  the operator GUI
#   app/                      the command line (and bench/reference_pipeline.h, its reference kernel)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
declare -A allowed=(
  [core]="core"
  [nodes]="core nodes"
  [hw]="core hw"
  [planner]="core planner"
  [engine]="core nodes hw engine"
  [robot]="core nodes hw planner engine robot"
  [monitor]="core nodes hw planner engine robot monitor"
  [app]="core nodes hw planner engine robot monitor bench app"
)
status=0
for folder in "${!allowed[@]}"; do
  [[ -d "$root/$folder" ]] || continue
  while IFS=: read -r file line include; do
    target=$(sed -E 's/^#include "([a-z_]+)\/.*/\1/' <<<"$include")
    if [[ " ${allowed[$folder]} " != *" $target "* ]]; then
      echo "check_layers: ${file#"$root"/}:$line: $folder/ includes $target/ ($include)" >&2
      status=1
    fi
  done < <(grep -rnE '^#include "[a-z_]+/' "$root/$folder" --include='*.h' --include='*.cpp' |
           sed -E 's/^([^:]+):([0-9]+):(.*)$/\1:\2:\3/' || true)
done
exit $status
