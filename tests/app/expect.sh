# Sourced by the program's test scripts: `expect` runs a command and checks its exit code and output,
# counting into `passed` and `failed`.
passed=0
failed=0

expect() {  # expect NAME WANT_RC GREP_PATTERN(stdout+stderr) -- command...
  local name="$1" want="$2" pattern="$3"
  shift 4
  local output rc
  output=$("$@" 2>&1)
  rc=$?
  if [ "$rc" -eq "$want" ] && grep -q -- "$pattern" <<<"$output"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL $name: exit $rc (want $want), output:"
    echo "$output" | head -5
  fi
}
