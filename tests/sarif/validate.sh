#!/usr/bin/env bash
# Validates the SARIF of every diagnostics case with Microsoft's SARIF
# Multitool (`@microsoft/sarif-multitool` from the npm registry), the
# reference validator: it must report no error and no warning.
#
#   tests/sarif/validate.sh [SKELC]
#
# SKELC is the skelc binary to use (default: `cargo build`, then
# target/debug/skelc). The multitool is installed with npm on first use into
# $SKELC_CI_CACHE (default ~/.cache/skelc-ci), outside the repository; it is
# a self-contained .NET program shipped in the npm package, so only node
# and npm are needed. The SARIF files are written to
# target/sarif-cases/<case>.sarif and kept for inspection.
#
# A case's `cmd` is run in its directory with `--format sarif` (in place of
# any `--format` it has); `check`
# writes SARIF on stdout, `build` and `import` on stderr. A case where skelc cannot run
# at all (exit 2) has no SARIF and is skipped with a line saying so. The
# multitool's notes (advice such as "consider a snippet") are kept in
# target/sarif-cases/multitool.txt but do not fail the run. `markers` has no SARIF format,
# so its capture is checked with `check --trc` against a one-joint skeleton,
# which reports the same capture problems.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"

if [[ $# -ge 1 ]]; then
    skelc="$(realpath "$1")"
else
    cargo build --quiet --locked
    skelc="${CARGO_TARGET_DIR:-$root/target}/debug/skelc"
fi

cache="${SKELC_CI_CACHE:-$HOME/.cache/skelc-ci}/sarif-multitool"
version=5.7.0
installed="$cache/node_modules/@microsoft/sarif-multitool/package.json"
if ! grep -q "\"version\": \"$version\"" "$installed" 2>/dev/null; then
    mkdir -p "$cache"
    npm install --prefix "$cache" --no-audit --no-fund --loglevel=error \
        "@microsoft/sarif-multitool@$version" >&2
fi
# The package's `bin.js` hands its arguments to a shell, which would split
# `--level "Error;Warning;Note"` at the semicolons: run the platform's
# binary (the path the package exports) directly. npm may skip the
# package's postinstall `chmod`, so make it executable here.
multitool="$(cd "$cache" && node -p 'require("@microsoft/sarif-multitool")')"
chmod u+x "$multitool"

out="${CARGO_TARGET_DIR:-$root/target}/sarif-cases"
rm -rf "$out"
mkdir -p "$out"
probe="$out/probe"
mkdir -p "$probe"
printf 'skeleton probe {\n    joint root = LASI\n}\n' > "$probe/probe.skel"

count=0
for dir in tests/diagnostics/*/; do
    case="$(basename "$dir")"
    # The cmd line splits at spaces, "..." keeping spaces (as in
    # tests/diagnostics.rs), which is how the shell reads it too.
    eval "args=($(cat "$dir/cmd"))"
    # A case that shows another format (`--format short`) is validated in
    # SARIF all the same: its `--format` pair gives way to ours.
    for i in "${!args[@]}"; do
        if [[ "${args[$i]}" == --format ]]; then
            unset 'args[i]' "args[$((i + 1))]"
            args=("${args[@]}")
            break
        fi
    done
    sarif="$out/$case.sarif"
    set +e
    case "${args[0]}" in
        check) (cd "$dir" && "$skelc" "${args[@]}" --format sarif >"$sarif" 2>/dev/null) ;;
        build|import) (cd "$dir" && "$skelc" "${args[@]}" --format sarif 2>"$sarif" >/dev/null) ;;
        markers) (cd "$dir" && "$skelc" check "$probe/probe.skel" --trc "${args[1]}" \
            --format sarif >"$sarif" 2>/dev/null) ;;
        # `tree` prints a tree, not diagnostics in a format: its case
        # (a misspelt `--skeleton`) has the same E0223 as `build`, whose
        # cases are validated.
        tree) echo "$case: \`skelc tree\` has no SARIF output, skipped"; continue ;;
        *) echo "$case: unknown command \`${args[0]}\`" >&2; exit 1 ;;
    esac
    status=$?
    set -e
    # Exit 2: skelc could not run at all (E0601, an output naming an
    # input): that is a report on stderr, not a diagnostic of any format.
    if [[ $status -eq 2 ]]; then
        echo "$case: skelc could not run (exit 2), no SARIF to validate"
        rm -f "$sarif"
        continue
    fi
    if [[ ! -s "$sarif" ]]; then
        echo "$case: \`skelc ${args[*]} --format sarif\` wrote no SARIF (exit $status)" >&2
        exit 1
    fi
    count=$((count + 1))
done

report="$out/multitool.txt"
set +e
"$multitool" validate --level "Error;Warning;Note" "$out"/*.sarif >"$report" 2>&1
status=$?
set -e
if [[ $status -ne 0 ]] || grep -Eq ': (error|warning) [A-Z]+[0-9]+' "$report"; then
    grep -E ': (error|warning) ' "$report" >&2 || cat "$report" >&2
    echo "sarif-multitool: the SARIF of the diagnostics cases is not clean (exit $status)" >&2
    exit 1
fi
echo "sarif-multitool: $count SARIF files, no error and no warning"
