#!/usr/bin/env bash
# Mutation testing of the physics core with cargo-mutants (`cargo install cargo-mutants`).
#   scripts/mutants.sh [--lib] [--test NAME]... [--only FILTER]... [--shard K/N] [--resume]
#                      [--in-diff FILE] [FILE...]
# Runs the mutants of FILE... (default: the core files listed below) against the library's
# tests, excluding the equivalent mutants of scripts/mutants-skip.txt, and writes its results
# under mutants.out/ (caught.txt, missed.txt, ...). Builds with the `mutants` profile
# (Cargo.toml: incremental, the library unoptimised, its dependencies optimised). --lib builds
# and runs only the unit tests beside the code, --test NAME (repeatable) that integration test
# too; --only FILTER (repeatable) runs only the tests whose names contain a FILTER (the fast
# ones of a slow binary; given to the test binaries, so --lib's tests are filtered too).
# --lib and --test go to every cargo call (`--cargo-arg`), so a mutant rebuilds only those
# binaries: with --lib about 2 s of build and 1-2 s of tests on 2 cores (it was 27 s when the
# build made every test binary). With neither, every test of the library is built and runs
# (a minute or more a mutant). --shard K/N runs the K-th of N slices, for several
# machines or runs; --resume skips the mutants an earlier run here caught (cargo-mutants'
# --iterate), so a stopped run goes on where it was; --in-diff FILE only the mutants of the
# lines a diff (`git diff main > FILE`) touches, as before each submission; --timeout S
# (default 300) stops a mutant's tests after S seconds (a mutant that hangs them). Other options
# (--list, -j N, ...) go to cargo-mutants.
set -euo pipefail
cd "$(dirname "$0")/.."
timeout=300
args=(-p deforma --profile mutants)
tests=()
only=()
files=()
while [ $# -gt 0 ]; do
  case "$1" in
    --lib) tests+=(--cargo-arg=--lib); shift ;;
    --test) tests+=("--cargo-arg=--test=$2"); shift 2 ;;
    --only) only+=("$2"); shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --shard) args+=(--shard "$2"); shift 2 ;;
    --resume) args+=(--iterate); shift ;;
    --in-diff) args+=(--in-diff "$2"); shift 2 ;;
    -j|--jobs) args+=(--jobs "$2"); shift 2 ;;
    -*) args+=("$1"); shift ;; # any other option of cargo-mutants (--list, ...)
    *) files+=("$1"); shift ;;
  esac
done
if [ ${#files[@]} -eq 0 ]; then
  files=(crates/deforma/src/net/spring.rs crates/deforma/src/forces.rs crates/deforma/src/term.rs
         crates/deforma/src/contact.rs crates/deforma/src/net/mod.rs crates/deforma/src/net/kernel.rs
         crates/deforma/src/net/fused.rs crates/deforma/src/net/lanes.rs crates/deforma/src/net/flat.rs crates/deforma/src/net/update.rs
         crates/deforma/src/net/avx512.rs crates/deforma/src/net/real.rs
         crates/deforma/src/integrate.rs crates/deforma/src/implicit.rs crates/deforma/src/goal/mod.rs
         crates/deforma/src/goal/monitor.rs crates/deforma/src/waves/wave.rs crates/deforma/src/waves/ball.rs
         crates/deforma/src/waves/spectrum.rs crates/deforma/src/waves/fft.rs crates/deforma/src/waves/trig.rs
         crates/deforma/src/waves/stream.rs crates/deforma/src/waves/mod.rs
         crates/deforma/src/waves/heightmap.rs crates/deforma/src/waves/surface.rs
         crates/deforma/src/collide.rs crates/deforma/src/wind.rs crates/deforma/src/goal/hands.rs
         crates/deforma/src/events.rs crates/deforma/src/body.rs crates/deforma/src/sea.rs)
fi
args+=(--timeout "$timeout")
for f in "${files[@]}"; do args+=(--file "$f"); done
while IFS= read -r re; do
  case "$re" in ''|'#'*) continue ;; esac
  args+=(--exclude-re "$re")
done < scripts/mutants-skip.txt
if [ ${#only[@]} -gt 0 ]; then
  exec cargo mutants "${args[@]}" ${tests[@]+"${tests[@]}"} -- -- "${only[@]}"
fi
exec cargo mutants "${args[@]}" ${tests[@]+"${tests[@]}"}
