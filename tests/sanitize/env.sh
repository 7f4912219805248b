# Sourced by scripts/test --sanitize: how the ASan + UBSan build (GAML_SANITIZE) reports.
# Leak checking stays on; only the third-party leaks of lsan.supp are suppressed. Any UBSan
# report aborts the test (-fno-sanitize-recover=undefined, halt_on_error).
_gaml_sanitize_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$_gaml_sanitize_dir/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$_gaml_sanitize_dir/ubsan.supp
unset _gaml_sanitize_dir
