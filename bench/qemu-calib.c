/* bench/qemu-calib.c: calibration for bench/qemu-insn.sh's instruction counter. The loop below
 * executes exactly 2 guest instructions per iteration (subtract-and-set-flags, branch if not
 * zero: written in assembly so no compiler can change it), run 100000 * D times for the digit D
 * of argv[1]; everything else the program does is the same for any D. So the counts of
 * "prog 1" and "prog 3" must differ by exactly 2 * 200000 = 400000. */
int main(int argc, char **argv)
{
    unsigned n = argc > 1 ? (unsigned)(argv[1][0] - '0') * 100000u : 100000u;
#if defined(__aarch64__)
    __asm__ volatile("1: subs %w0, %w0, #1\n\tb.ne 1b" : "+r"(n) : : "cc");
#elif defined(__arm__)
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
#elif defined(__i386__) || defined(__x86_64__)
    __asm__ volatile("1: dec %0\n\tjnz 1b" : "+r"(n) : : "cc");
#else
#error "bench/qemu-calib.c: no calibration loop for this target"
#endif
    return (int)n;
}
