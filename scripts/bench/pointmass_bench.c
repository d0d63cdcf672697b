/*
 * pointmass_bench.c: how fast is one co-simulation step of the PointMass FMU
 * seen from a native master? Not a test: it reports, it asserts nothing.
 * Build and run it with scripts/bench/run.sh.
 *
 *   pointmass_bench <PointMass.so> [--iterations N] [--repeats R]
 *                   [--warmup W] [--xml modelDescription.xml] [--callgrind]
 *
 * One iteration = fmi2SetReal of the 6 inputs (one call), fmi2DoStep(t, 0.01),
 * fmi2GetReal of 12 outputs (one call). The inputs stay at trim (thrust[1] =
 * trimThrust, alphaCommand = trimAlpha, fuelFlow = 0) so that the flight stays
 * physical for N = 1e6 steps (10,000 s). Each repeat starts from the same FMU
 * state (fmi2SetFMUstate, outside the timed region), after a warm-up. Times
 * are CLOCK_MONOTONIC over the whole loop, divided by N; min and median of
 * the repeats are printed for: the full iteration, fmi2DoStep alone, and the
 * fmi2SetReal + fmi2GetReal pair alone; and fmi2DoStep alone over the first
 * 100 s of flight only (a step's cost can depend on the absolute time).
 *
 * --callgrind: run the full loop once only (no warm-up), for
 *   valgrind --tool=callgrind --toggle-collect=bench_loop_full, which counts
 *   the instructions of exactly N iterations.
 */
#define _XOPEN_SOURCE 700
#include "fmi2_loader.h"

#include <math.h>
#include <time.h>

static const double H = 0.01;

#define NOINLINE __attribute__((noinline))

static double now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

typedef struct {
    const fmi2_api *f;
    fmi2Component c;
    const fmi2ValueReference *vin, *vout;
    const double *u;
    double y[PM_NOUT];
    double t;
    int status; /* OR of all statuses: 0 if every call returned fmi2OK */
} bench;

/* The timed loops; not static so that callgrind can toggle on them by name. */
NOINLINE void bench_loop_full(bench *b, long n) {
    const fmi2_api *f = b->f;
    int st = 0;
    double t = b->t;
    for (long i = 0; i < n; i++) {
        st |= (int)f->fmi2SetReal(b->c, b->vin, PM_NIN, b->u);
        st |= (int)f->fmi2DoStep(b->c, t, H, fmi2True);
        st |= (int)f->fmi2GetReal(b->c, b->vout, PM_NOUT, b->y);
        t += H;
    }
    b->t = t;
    b->status |= st;
}

NOINLINE void bench_loop_step(bench *b, long n) {
    const fmi2_api *f = b->f;
    int st = 0;
    double t = b->t;
    for (long i = 0; i < n; i++) {
        st |= (int)f->fmi2DoStep(b->c, t, H, fmi2True);
        t += H;
    }
    b->t = t;
    b->status |= st;
}

NOINLINE void bench_loop_setget(bench *b, long n) {
    const fmi2_api *f = b->f;
    int st = 0;
    for (long i = 0; i < n; i++) {
        st |= (int)f->fmi2SetReal(b->c, b->vin, PM_NIN, b->u);
        st |= (int)f->fmi2GetReal(b->c, b->vout, PM_NOUT, b->y);
    }
    b->status |= st;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef void loop_fn(bench *, long);

/* ns per iteration: min and median over `repeats`, each from `state`. */
static void measure(bench *b, loop_fn *loop, long n, int repeats, fmi2FMUstate state,
                    double t0, double *min, double *median) {
    double ns[64];
    for (int r = 0; r < repeats; r++) {
        b->f->fmi2SetFMUstate(b->c, state);
        b->t = t0;
        double start = now_ns();
        loop(b, n);
        ns[r] = (now_ns() - start) / (double)n;
    }
    qsort(ns, (size_t)repeats, sizeof ns[0], cmp_double);
    *min = ns[0];
    *median = repeats % 2 ? ns[repeats / 2] : 0.5 * (ns[repeats / 2 - 1] + ns[repeats / 2]);
}

int main(int argc, char **argv) {
    const char *so = NULL, *xml_path = NULL;
    long n = 1000000, warmup = 10000;
    int repeats = 5, callgrind = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--iterations") && i + 1 < argc) n = (long)strtod(argv[++i], NULL);
        else if (!strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--warmup") && i + 1 < argc) warmup = (long)strtod(argv[++i], NULL);
        else if (!strcmp(argv[i], "--xml") && i + 1 < argc) xml_path = argv[++i];
        else if (!strcmp(argv[i], "--callgrind")) callgrind = 1;
        else if (argv[i][0] != '-' && so == NULL) so = argv[i];
        else {
            fprintf(stderr, "usage: %s <PointMass.so> [--iterations N] [--repeats R] [--warmup W] [--xml FILE] [--callgrind]\n", argv[0]);
            return 2;
        }
    }
    if (so == NULL || n < 1 || repeats < 1 || repeats > 64 || warmup < 0) {
        fprintf(stderr, "usage: %s <PointMass.so> [--iterations N] [--repeats R (1..64)] [--warmup W] [--xml FILE] [--callgrind]\n", argv[0]);
        return 2;
    }

    void *h = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    fmi2_api f;
    if (h == NULL || fmi2_resolve(h, &f, 0) != 0) {
        fprintf(stderr, "cannot load %s: %s\n", so, h ? "missing fmi2 functions" : dlerror());
        return 1;
    }
    char *xml = xml_path ? fmi2_read_file(xml_path) : fmi2_xml_from_library(h);
    pm_vars v;
    if (xml == NULL || !pm_vars_from_xml(xml, &v)) {
        fprintf(stderr, "cannot read the modelDescription\n");
        return 1;
    }
    free(xml);

    fmi2_log_sink sink;
    memset(&sink, 0, sizeof sink);
    sink.echo = 1;
    fmi2CallbackFunctions cb = {fmi2_logger, calloc, free, NULL, &sink};
    fmi2Component c = f.fmi2Instantiate("bench", fmi2CoSimulation, v.guid, "", &cb, fmi2False, fmi2False);
    if (c == NULL || f.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
        f.fmi2EnterInitializationMode(c) != fmi2OK || f.fmi2ExitInitializationMode(c) != fmi2OK) {
        fprintf(stderr, "initialization failed\n");
        return 1;
    }
    fmi2ValueReference trim_vr[2] = {v.trim_thrust, v.trim_alpha};
    double trim[2];
    if (f.fmi2GetReal(c, trim_vr, 2, trim) != fmi2OK) return 1;
    double u[PM_NIN] = {trim[0], 0.0, 0.0, 0.0, trim[1], 0.0};

    bench b;
    memset(&b, 0, sizeof b);
    b.f = &f;
    b.c = c;
    b.vin = v.in;
    b.vout = v.out;
    b.u = u;

    if (callgrind) {
        bench_loop_full(&b, n);
        printf("callgrind: %ld iterations, status %s\n", n, b.status ? "NOT all fmi2OK" : "all fmi2OK");
        f.fmi2FreeInstance(c);
        return b.status ? 1 : 0;
    }

    fmi2FMUstate start_state = NULL; /* t = 0 */
    if (f.fmi2GetFMUstate(c, &start_state) != fmi2OK) return 1;
    bench_loop_full(&b, warmup);
    double y0[PM_NOUT];
    memcpy(y0, b.y, sizeof y0);
    double t0 = b.t;
    fmi2FMUstate state = NULL;
    if (b.status || f.fmi2GetFMUstate(c, &state) != fmi2OK) {
        fprintf(stderr, "warm-up failed\n");
        return 1;
    }

    double full_min, full_med, step_min, step_med, sg_min, sg_med;
    measure(&b, bench_loop_full, n, repeats, state, t0, &full_min, &full_med);
    double y1[PM_NOUT];
    memcpy(y1, b.y, sizeof y1);
    int full_status = b.status;
    measure(&b, bench_loop_step, n, repeats, state, t0, &step_min, &step_med);
    measure(&b, bench_loop_setget, n, repeats, state, t0, &sg_min, &sg_med);
    /* The cost of a step may depend on the absolute time (round-off in
     * t + h - t): doStep alone over the first 100 s of flight, for comparison. */
    long n_early = n < 10000 ? n : 10000;
    double early_min, early_med;
    measure(&b, bench_loop_step, n_early, repeats, start_state, 0.0, &early_min, &early_med);

    printf("PointMass FMU, native master: %ld iterations of %.2f s (%.0f s of flight), %d repeats, warm-up %ld\n",
           n, H, n * H, repeats, warmup);
    printf("  setReal(6) + doStep + getReal(12): min %8.1f ns/step   median %8.1f ns/step   real-time factor %.3g (min) %.3g (median)\n",
           full_min, full_med, H * 1e9 / full_min, H * 1e9 / full_med);
    printf("  doStep alone:                      min %8.1f ns/step   median %8.1f ns/step\n", step_min, step_med);
    printf("  doStep alone, first %4.0f s only:   min %8.1f ns/step   median %8.1f ns/step\n", n_early * H,
           early_min, early_med);
    printf("  setReal(6) + getReal(12) alone:    min %8.1f ns/call   median %8.1f ns/call\n", sg_min, sg_med);
    printf("  target <= 100 ns/step (1e5 x real time): %s\n", full_min <= 100.0 ? "reached" : "not reached");
    printf("  all calls returned fmi2OK: %s; %d message(s) logged\n",
           (full_status | b.status) == 0 ? "yes" : "NO", sink.count);
    printf("  flight over %.0f s at trim: altitude %.3f -> %.3f m, airspeed %.4f -> %.4f m/s, north %.0f -> %.0f m\n",
           n * H, y0[9], y1[9], y0[10], y1[10], y0[0], y1[0]);
    printf("RESULT full_min_ns=%.2f full_median_ns=%.2f rtf_min=%.0f dostep_min_ns=%.2f dostep_median_ns=%.2f "
           "setget_min_ns=%.2f setget_median_ns=%.2f dostep_early_min_ns=%.2f\n",
           full_min, full_med, H * 1e9 / full_min, step_min, step_med, sg_min, sg_med, early_min);

    f.fmi2FreeFMUstate(c, &state);
    f.fmi2FreeFMUstate(c, &start_state);
    f.fmi2Terminate(c);
    f.fmi2FreeInstance(c);
    dlclose(h);
    return (full_status | b.status) == 0 ? 0 : 1;
}
