# Sourced by scripts/instructions, scripts/instructions-vs-soar and scripts/race-peers (not
# run on its own): the kernel workloads' small input files and the callgrind instruction count.

# Write the counting agent to file $1, without its per-step `write`, counting to $2.
counting_agent() {
  sed "s/(write |count: | (+ <c> 1) (crlf))//; s/\^limit 10)/^limit $2)/" \
    examples/agents/count.soar > "$1"
}

# Write the workloads' files into directory $1: the counting agent for 100,000 decisions,
# and the pre-command files that set up Arithmetic, CountTest and Miss Manners as
# ../shared/bench/README.md says.
prepare_workloads() {
  local dir=$1
  counting_agent "$dir/count100k.soar" 100000
  printf 'srand 3\n' > "$dir/srand3.soar"
  printf 'chunk never\n' > "$dir/chunknever.soar"
  printf 'srand 3\ndecide indifferent-selection --epsilon-greedy\ndecide indifferent-selection --epsilon 0\n' \
    > "$dir/manners.soar"
}

# Run callgrind with its options, then `--`, then the command (its output discarded; a run
# stopped by its decision limit exits 3, which is expected here), and print what the sed
# script $1 takes from callgrind's "Collected" summary line. $tmp must be a scratch
# directory; $0 names the caller in the error.
callgrind_summary() {
  local script=$1 opts=()
  shift
  while [[ $1 != -- ]]; do
    opts+=("$1")
    shift
  done
  shift
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "${opts[@]}" "$@" \
    >/dev/null 2>"$tmp/valgrind.txt" || true
  local n
  n=$(sed -n "$script" "$tmp/valgrind.txt")
  if [[ -z "$n" ]]; then
    echo "$0: no count from valgrind for $*:" >&2
    cat "$tmp/valgrind.txt" >&2
    exit 1
  fi
  echo "$n"
}

# The instructions callgrind counts for the command given.
collected() {
  callgrind_summary 's/.*Collected : *\([0-9]*\).*/\1/p' -- "$@"
}

# The data-cache misses of the command given under callgrind's cache simulation, with a
# 48 KB first level and a 2 MB last level (one core's L2 here: the large shared L3 of these
# machines is what makes their timings of memory-bound work so noisy). Prints the last-level
# data misses (reads plus writes). Exact, like the instruction count; about three times slower.
missed() {
  # Collected: Ir Dr Dw I1mr D1mr D1mw ILmr DLmr DLmw
  local n
  n=$(callgrind_summary 's/.*Collected :\( *[0-9]*\)\{7\} *\([0-9]*\) *\([0-9]*\).*/\2 \3/p' \
    --cache-sim=yes --D1=49152,12,64 --LL=2097152,16,64 -- "$@") || exit 1
  echo $((${n% *} + ${n#* }))
}
