#!/bin/bash
# Resolves held-out sets with the goal phrasing and resolver of an older commit:
#   training/results/mt50-scripted-gate/sets-an-aw/resolve_at.sh COMMIT SET[,SET..] > OUT
# (from the repo root, ROS env sourced). The commit's tree runs in a temporary git worktree, with
# today's held-out files and resolve_heldout.py copied in (a set written after COMMIT is read the
# same way), and PYTHONPATH pointing at its training/.
set -euo pipefail
commit=$1 sets=$2
root=$(git rev-parse --show-toplevel)
tree=$(mktemp -d)/tree
git -C "$root" worktree add -q --detach "$tree" "$commit"
trap 'git -C "$root" worktree remove --force "$tree"' EXIT
cp "$root"/training/lexpol/data/heldout_mt50_*.tsv "$tree/training/lexpol/data/"
cp "$root/scripts/resolve_heldout.py" "$tree/scripts/"
cd "$tree"
echo "# commit $commit: python scripts/resolve_heldout.py MT50 --encoder all-MiniLM-L6-v2+goal+words --resolution classifier --texts $sets"
PYTHONPATH="$tree/training:${PYTHONPATH:-}" python scripts/resolve_heldout.py MT50 \
    --encoder all-MiniLM-L6-v2+goal+words --resolution classifier --texts "$sets" 2>/dev/null
