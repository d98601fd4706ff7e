// Compiled into warpreel and warpreel_tests only with WARPREEL_SANITIZE: the sanitizer runtime's
// defaults, so that a sanitizer build behaves the same whether it is run by .ci/sanitize, by a test
// or by hand (ASAN_OPTIONS from the environment overrides only the flags it names).
//
// intercept_tls_get_addr=0: GCC 12's runtime guesses a dynamic TLS block's extent from a glibc
// 2.19 header whenever the block's address is 16 past a page, and glibc 2.36 takes the block from
// malloc, so 2-6 renders in 48 read a garbage range (0xc77 + 128 GiB, for a small block of one of
// the video module's libraries) and LeakSanitizer's tracer took SIGSEGV at exit. Without the
// interception the blocks are still heap chunks, reached from the thread's DTV, so LSan scans
// them as it scans any reachable chunk.
extern "C" __attribute__((visibility("default"), used)) const char* __asan_default_options() {
  return "intercept_tls_get_addr=0";
}
