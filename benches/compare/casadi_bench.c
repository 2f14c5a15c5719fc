/* Timing / instruction-count harness of the CasADi C code generated from our exported graphs
 * (`tests/casadi/run.sh --c-out DIR`), the C side of benches/compare/run.sh; same states, timing
 * method and command line as benches/examples/time_ours.rs:
 *   casadi_bench time [FUNCTION...] | count FUNCTION N | check | list
 * Build: gcc -O3 -march=native -IDIR casadi_bench.c DIR/<function>.c ... -lm */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"

#include "centroidal_map.h"
#include "centroidal_map_time_variation.h"
#include "centroidal_map_and_time_variation.h"
#include "centroidal_momentum.h"
#include "center_of_mass.h"
#include "mass_matrix.h"
#include "rnea.h"
#include "aba.h"

typedef int (*eval_fn)(const casadi_real**, casadi_real**, casadi_int*, casadi_real*, int);
typedef int (*work_fn)(casadi_int*, casadi_int*, casadi_int*, casadi_int*);
typedef casadi_int (*count_fn)(void);
typedef const casadi_int* (*sp_fn)(casadi_int);

typedef struct {
    const char* name;
    eval_fn eval;
    work_fn work;
    count_fn n_in, n_out;
    sp_fn sparsity_in, sparsity_out;
} function;

#define F(n) {#n, n, n##_work, n##_n_in, n##_n_out, n##_sparsity_in, n##_sparsity_out}
static const function FUNCTIONS[] = {
    F(centroidal_map), F(centroidal_map_time_variation), F(centroidal_map_and_time_variation),
    F(centroidal_momentum), F(center_of_mass), F(mass_matrix), F(rnea), F(aba),
};
#define NFUN ((int)(sizeof FUNCTIONS / sizeof FUNCTIONS[0]))

/* Everything one function needs, allocated once outside the timed loop. */
typedef struct {
    const function* f;
    const bench_state* st;
    const casadi_real** arg;
    casadi_real** res;
    casadi_int* iw;
    casadi_real* w;
    casadi_real* out[2];
    casadi_int n_in;
    casadi_int pick; /* the output element that goes into the sink */
    double sink;
} ctx;

static void setup(ctx* c, const function* f, const bench_state* st) {
    casadi_int sz_arg, sz_res, sz_iw, sz_w;
    f->work(&sz_arg, &sz_res, &sz_iw, &sz_w);
    c->f = f;
    c->st = st;
    c->arg = calloc(sz_arg, sizeof *c->arg);
    c->res = calloc(sz_res, sizeof *c->res);
    c->iw = calloc(sz_iw ? sz_iw : 1, sizeof *c->iw);
    c->w = calloc(sz_w ? sz_w : 1, sizeof *c->w);
    c->n_in = f->n_in();
    for (casadi_int k = 0; k < f->n_out(); ++k) {
        const casadi_int* sp = f->sparsity_out(k);
        c->out[k] = calloc(sp[0] * sp[1], sizeof(casadi_real));
        c->res[k] = c->out[k];
        if (k == 0) c->pick = sp[0] * sp[1] > 7 ? 7 : sp[0] * sp[1] - 1;
    }
    c->sink = 0;
}

static inline double call(ctx* c, long i) {
    const bench_state* s = &c->st[i & (BENCH_NSTATES - 1)];
    c->arg[0] = s->q;
    if (c->n_in > 1) c->arg[1] = s->v;
    if (c->n_in > 2) c->arg[2] = s->a;
    if (c->f->eval(c->arg, c->res, c->iw, c->w, 0)) {
        fprintf(stderr, "casadi_bench: %s returned non-zero\n", c->f->name);
        exit(1);
    }
    return c->out[0][c->pick];
}

static double loop(void* p, long k) {
    ctx* c = p;
    double acc = 0, t0 = bench_now_ns();
    for (long i = 0; i < k; ++i) acc += call(c, i);
    double dt = bench_now_ns() - t0;
    c->sink += acc;
    return dt;
}

static const function* find(const char* name) {
    for (int i = 0; i < NFUN; ++i)
        if (!strcmp(FUNCTIONS[i].name, name)) return &FUNCTIONS[i];
    fprintf(stderr, "casadi_bench: unknown function %s\n", name);
    exit(2);
}

int main(int argc, char** argv) {
    static bench_state st[BENCH_NSTATES];
    /* the robot's nq and nv: the sizes of rnea's inputs q and v */
    bench_states(st, (int)rnea_sparsity_in(0)[0], (int)rnea_sparsity_in(1)[0]);
    /* BENCH_OUT_PAD bytes on the heap before the outputs and work arrays (setup's callocs): the placement
       stage moves them through a page with it, as time_ours.rs does its outputs. */
    const char* pad_env = getenv("BENCH_OUT_PAD");
    volatile char* pad = malloc(pad_env ? (size_t)atol(pad_env) + 1 : 1);
    pad[0] = 1;
    double sink = 0;
    if (argc >= 2 && !strcmp(argv[1], "time")) {
        int n = argc > 2 ? argc - 2 : NFUN;
        printf("{");
        for (int i = 0; i < n; ++i) {
            const function* f = argc > 2 ? find(argv[2 + i]) : &FUNCTIONS[i];
            ctx c;
            setup(&c, f, st);
            double ns = bench_time(loop, &c);
            sink += c.sink;
            printf("%s\"%s\": %.2f", i ? ", " : "", f->name, ns);
        }
        printf("}\n");
        fprintf(stderr, "sink %g\n", sink);
    } else if (argc == 4 && !strcmp(argv[1], "count")) {
        ctx c;
        setup(&c, find(argv[2]), st);
        long n = atol(argv[3]);
        for (long i = 0; i < n; ++i) sink += call(&c, i);
        printf("%g\n", sink);
    } else if (argc == 2 && !strcmp(argv[1], "check")) {
        /* outputs at state 0, row-major (CasADi's are column-major), outputs concatenated */
        printf("{");
        for (int i = 0; i < NFUN; ++i) {
            ctx c;
            setup(&c, &FUNCTIONS[i], st);
            call(&c, 0);
            printf("%s\"%s\": [", i ? ", " : "", c.f->name);
            int first = 1;
            for (casadi_int k = 0; k < c.f->n_out(); ++k) {
                const casadi_int* sp = c.f->sparsity_out(k);
                for (casadi_int r = 0; r < sp[0]; ++r)
                    for (casadi_int col = 0; col < sp[1]; ++col) {
                        printf("%s%.17g", first ? "" : ",", c.out[k][r + sp[0] * col]);
                        first = 0;
                    }
            }
            printf("]");
        }
        printf("}\n");
    } else if (argc == 2 && !strcmp(argv[1], "list")) {
        for (int i = 0; i < NFUN; ++i) puts(FUNCTIONS[i].name);
    } else {
        fprintf(stderr, "usage: casadi_bench time [FUNCTION...] | count FUNCTION N | check | list\n");
        return 2;
    }
    return 0;
}
