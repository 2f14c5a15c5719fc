/* Shared by casadi_bench.c and pinocchio_bench.cpp (C and C++): the input states and the timing
 * method, kept identical to benches/examples/time_ours.rs (see README.md next to this file).
 *
 *  - 64 states, splitmix64 seeded 12345, every coordinate uniform in [-1, 1), the quaternion
 *    q[3..7] normalised; per state the draws are q (nq), then v (nv), then a / tau (nv); nq and nv
 *    are the robot's, known at run time (from the model or the CasADi functions' input sizes), so
 *    one build of the Pinocchio harness serves every robot;
 *  - bench_time(): K doubled until one loop of K calls takes >= 0.5 ms, then K scaled so that a loop
 *    takes ~2 ms (from the fastest of 3 loops, robust to preemption), then 31 loops; the result is
 *    the median of the 31 per-call times, in ns. */
#ifndef BENCH_COMMON_H
#define BENCH_COMMON_H
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <time.h>

/* Room for nq, nv up to this; bench_states() refuses larger robots. */
#define BENCH_MAXN 256
#define BENCH_NSTATES 64
#define BENCH_REPS 31
#define BENCH_TARGET_NS 2.0e6
#define BENCH_CAL_NS 0.5e6

typedef struct {
    double q[BENCH_MAXN], v[BENCH_MAXN], a[BENCH_MAXN];
} bench_state;

static uint64_t bench_rng_state;
static uint64_t bench_next(void) {
    uint64_t z = (bench_rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double bench_uniform(void) {
    return (double)(bench_next() >> 11) * (1.0 / 9007199254740992.0) * 2.0 - 1.0;
}
static void bench_states(bench_state* st, int nq, int nv) {
    if (nq < 9 || nq > BENCH_MAXN || nv < 8 || nv > BENCH_MAXN) {
        fprintf(stderr, "bench_states: nq = %d, nv = %d: need a free-flyer root, two joints or more and nq, nv <= %d\n",
                nq, nv, BENCH_MAXN);
        exit(2);
    }
    bench_rng_state = 12345;
    for (int k = 0; k < BENCH_NSTATES; ++k) {
        bench_state* s = &st[k];
        for (int i = 0; i < nq; ++i) s->q[i] = bench_uniform();
        double n = sqrt(s->q[3] * s->q[3] + s->q[4] * s->q[4] + s->q[5] * s->q[5] + s->q[6] * s->q[6]);
        for (int i = 3; i < 7; ++i) s->q[i] /= n;
        for (int i = 0; i < nv; ++i) s->v[i] = bench_uniform();
        for (int i = 0; i < nv; ++i) s->a[i] = bench_uniform();
    }
}

static double bench_now_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static int bench_cmp(const void* a, const void* b) {
    double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

/* loop(ctx, k) runs k calls (cycling the states) and returns the elapsed ns. */
typedef double (*bench_loop_fn)(void* ctx, long k);

static double bench_time(bench_loop_fn loop, void* ctx) {
    long k = 1;
    double dt;
    while ((dt = loop(ctx, k)) < BENCH_CAL_NS) k *= 2;
    for (int i = 0; i < 2; ++i) {
        double d = loop(ctx, k);
        if (d < dt) dt = d;
    }
    k = (long)(k * BENCH_TARGET_NS / dt + 0.5);
    if (k < 1) k = 1;
    double per_call[BENCH_REPS];
    for (int r = 0; r < BENCH_REPS; ++r) per_call[r] = loop(ctx, k) / (double)k;
    qsort(per_call, BENCH_REPS, sizeof per_call[0], bench_cmp);
    return per_call[BENCH_REPS / 2];
}
#endif
