#!/usr/bin/env bash
# Regenerates the golden episode summaries (tests/golden/*.json) from the current
# build. Only on purpose: say why in the commit message (what changed the episodes).
#
#   tools/regenerate_goldens.sh [BUILD_DIR]      # default build/release
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
cmake --build "$build" --target test_sim_episode singulate
SINGULATE_REGENERATE_GOLDENS=1 "$build/tests/test_sim_episode" --gtest_filter='Shipped/EpisodeGolden.*'
git status --short tests/golden/
