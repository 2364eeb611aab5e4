# Sourced by scripts/instructions and scripts/instructions-vs-soar (not run on its own):
# the kernel workloads' small input files and the callgrind instruction count.

# Write the workloads' files into directory $1: the counting agent for 100,000 decisions
# (without its per-step `write`), and the pre-command files that set up Arithmetic, CountTest
# and Miss Manners as ../shared/bench/README.md says.
prepare_workloads() {
  local dir=$1
  sed 's/(write |count: | (+ <c> 1) (crlf))//; s/\^limit 10)/^limit 100000)/' \
    examples/agents/count.soar > "$dir/count100k.soar"
  printf 'srand 3\n' > "$dir/srand3.soar"
  printf 'chunk never\n' > "$dir/chunknever.soar"
  printf 'srand 3\ndecide indifferent-selection --epsilon-greedy\ndecide indifferent-selection --epsilon 0\n' \
    > "$dir/manners.soar"
}

# The instructions callgrind counts for the command given (its output discarded; a run
# stopped by its decision limit exits 3, which is expected here). $tmp must be a scratch
# directory; $0 names the caller in the error.
collected() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" >/dev/null 2>"$tmp/valgrind.txt" || true
  local n
  n=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$tmp/valgrind.txt")
  if [[ -z "$n" ]]; then
    echo "$0: no count from valgrind for $*:" >&2
    cat "$tmp/valgrind.txt" >&2
    exit 1
  fi
  echo "$n"
}
