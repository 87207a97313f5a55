#!/usr/bin/env bash
# Runs the README's batch commands as written: every line of its ```sh blocks that sets U= or
# uses --csv, in a scratch folder holding the repository's data/ and examples/ and build/armkin.
# Each must exit 0, and the CSV files they write must hold only good rows.
#   tests/readme_commands.sh SOURCE_DIR ARMKIN_BINARY SCRATCH_DIR
set -euo pipefail
source_dir=$1 armkin=$2 scratch=$3
rm -rf "$scratch"
mkdir -p "$scratch/build"
ln -s "$source_dir/data" "$scratch/data"
ln -s "$source_dir/examples" "$scratch/examples"
ln -s "$armkin" "$scratch/build/armkin"
cd "$scratch"

# The lines, comments after two spaces and a # dropped.
mapfile -t lines < <(awk '/^```sh$/ {in_sh = 1; next} /^```/ {in_sh = 0} in_sh' \
  "$source_dir/README.md" | grep -E '^U=|--csv' | sed -E 's/  +#.*$//')
[ "${#lines[@]}" -ge 4 ] || { echo "expected at least 4 batch lines in README.md, got ${#lines[@]}" >&2; exit 1; }
for line in "${lines[@]}"; do
  echo "\$ $line"
  bash -c "set -euo pipefail; U=\${U:-}; $line" > out.txt 2> err.txt || {
    echo "failed: $line" >&2; cat err.txt out.txt >&2; exit 1; }
  # The U= lines are kept for the lines that follow.
  case "$line" in U=*) eval "export $line" ;; esac
  if grep -qE 'invalid_input|unreachable|not_converged' out.txt; then
    echo "failed rows from: $line" >&2; cat out.txt >&2; exit 1
  fi
  head -n 3 out.txt
done
for csv in *.csv; do
  [ -s "$csv" ] || { echo "$csv is empty" >&2; exit 1; }
  if grep -qE 'invalid_input|unreachable|not_converged' "$csv"; then
    echo "$csv holds failed rows:" >&2; cat "$csv" >&2; exit 1
  fi
  echo "$csv: $(($(wc -l < "$csv") - 1)) rows"
done
