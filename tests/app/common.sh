# What the CLI tests share, sourced as `. "$(dirname "$0")/common.sh"` with the grainflow
# binary as the script's first argument: strict variables, a scratch folder removed at exit,
# the failure flag and the one-line reporter.
set -u
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
say() { echo "$1: $2"; }
