/* The core's clock rate, measured: a chain of dependent integer adds retires one per cycle on
 * every x86-64 (and aarch64) core, so adds / seconds is cycles per second. Prints JSON. */
#include <stdio.h>
#include <time.h>

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(void) {
    const long iterations = 250000000; /* 8 adds each: 2e9 cycles, under a second at 2 GHz+ */
    double best_s = 1e30;
    long x = 0;
    for (int round = 0; round < 5; round++) {
        double start = now_s();
        for (long i = 0; i < iterations; i++) {
#if defined(__x86_64__)
            __asm__ volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
                             "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0" : "+r"(x));
#else
            __asm__ volatile("add %0, %0, #1\n\tadd %0, %0, #1\n\tadd %0, %0, #1\n\tadd %0, %0, #1\n\t"
                             "add %0, %0, #1\n\tadd %0, %0, #1\n\tadd %0, %0, #1\n\tadd %0, %0, #1" : "+r"(x));
#endif
        }
        double s = now_s() - start;
        if (s < best_s) best_s = s;
    }
    printf("{\"clock_ghz\": %.4f, \"adds\": %ld, \"best_s\": %.6f}\n",
           8.0 * iterations / best_s * 1e-9, 8 * iterations, best_s);
    return x == 0; /* keeps x live */
}
