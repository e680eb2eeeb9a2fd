# Sourced by valgrind_cycles.sh and valgrind_fuzz.sh: run_checked LABEL LOG COMMAND... runs
# COMMAND under valgrind memcheck, prints the LEAK and ERROR SUMMARY, and sets status=1 unless
# the command succeeded with 0 errors and 0 bytes definitely lost.
run_checked() {
    local label="$1" log="$2"
    shift 2
    local start
    start=$(date +%s)
    if ! valgrind --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=9 \
        --log-file="$log" "$@"; then
        echo "FAIL $label: valgrind or the driver failed (see $log)" >&2
        status=1
    fi
    echo "== $label under valgrind in $(( $(date +%s) - start )) s ($log)"
    sed -n '/LEAK SUMMARY/,/suppressed/p;/ERROR SUMMARY/p' "$log" | sed 's/^==[0-9]*== //'
    if ! grep -q "definitely lost: 0 bytes in 0 blocks" "$log" \
        && ! grep -q "All heap blocks were freed" "$log"; then
        echo "FAIL $label: memory definitely lost" >&2
        status=1
    fi
    if ! grep -q "ERROR SUMMARY: 0 errors" "$log"; then
        echo "FAIL $label: valgrind found errors" >&2
        status=1
    fi
}
