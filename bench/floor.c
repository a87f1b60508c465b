/* bench/floor.c: this machine's ceilings, for the floor estimate of docs/render.md: AVX2 FMA
 * throughput (GFLOP/s, 16 flops per 8-lane FMA) and memory bandwidth (GB/s of streaming writes
 * and reads over 256 MB), on 1 and 2 threads. Each figure is the best of 5 runs.
 *
 *   cc -O2 -mavx2 -mfma -pthread bench/floor.c -o floor && ./floor
 *
 * x86-64 with AVX2 only; it measures ceilings, not lutra. */
#include <immintrin.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BYTES (256u << 20)
#define FMA_ITERS 50000000u

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

typedef struct {
    int kind; /* 0 fma, 1 write, 2 read */
    float *buf;
    size_t n;
    float sink;
} task;

static void *run(void *arg)
{
    task *t = arg;
    if (t->kind == 0) {
        /* ten independent chains: enough to cover the FMA latency on two pipes */
        __m256 a[10], m = _mm256_set1_ps(0.999999f), c = _mm256_set1_ps(1e-7f);
        for (int k = 0; k < 10; k++) a[k] = _mm256_set1_ps((float)k);
        for (unsigned i = 0; i < FMA_ITERS; i++)
            for (int k = 0; k < 10; k++) a[k] = _mm256_fmadd_ps(a[k], m, c);
        __m256 s = a[0];
        for (int k = 1; k < 10; k++) s = _mm256_add_ps(s, a[k]);
        float o[8];
        _mm256_storeu_ps(o, s);
        t->sink = o[0];
    } else if (t->kind == 1) {
        __m256 v = _mm256_set1_ps(1.0f);
        for (size_t i = 0; i < t->n; i += 8) _mm256_stream_ps(t->buf + i, v);
        _mm_sfence();
    } else {
        __m256 s0 = _mm256_setzero_ps(), s1 = s0;
        for (size_t i = 0; i < t->n; i += 16) {
            s0 = _mm256_add_ps(s0, _mm256_load_ps(t->buf + i));
            s1 = _mm256_add_ps(s1, _mm256_load_ps(t->buf + i + 8));
        }
        float o[8];
        _mm256_storeu_ps(o, _mm256_add_ps(s0, s1));
        t->sink = o[0];
    }
    return NULL;
}

static double best(int kind, int threads, float *buf)
{
    double b = 1e30;
    for (int r = 0; r < 5; r++) {
        pthread_t th[2];
        task t[2];
        size_t per = BYTES / sizeof(float) / (size_t)threads;
        double t0 = now();
        for (int i = 0; i < threads; i++) {
            t[i] = (task){kind, buf + per * (size_t)i, per, 0};
            pthread_create(&th[i], NULL, run, &t[i]);
        }
        for (int i = 0; i < threads; i++) pthread_join(th[i], NULL);
        double dt = now() - t0;
        if (dt < b) b = dt;
    }
    return b;
}

int main(void)
{
    float *buf = aligned_alloc(64, BYTES);
    if (!buf) return 1;
    memset(buf, 0, BYTES);
    for (int th = 1; th <= 2; th++) {
        double f = best(0, th, buf), w = best(1, th, buf), r = best(2, th, buf);
        printf("%d thread%s: FMA %.1f GFLOP/s, stream write %.1f GB/s, read %.1f GB/s\n", th, th > 1 ? "s" : " ",
               16.0 * 10 * FMA_ITERS * th / f * 1e-9, BYTES / w * 1e-9, BYTES / r * 1e-9);
    }
    free(buf);
    return 0;
}
