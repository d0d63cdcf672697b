/*
 * threads.c: instances of one FMU stepped concurrently on several threads
 * must not interfere: each thread's trajectory is bit-identical (memcmp of
 * the output doubles after every step) to that of one instance stepped alone.
 *
 *   gcc -std=c99 -Wall -Wextra -Werror -I<fmpy>/c-code threads.c -ldl -lm -pthread
 *   ./threads <PointMass.so> [steps = 3000] [threads = 4]
 *
 * Two rounds: (a) each thread instantiates, steps and frees its own instance;
 * (b) the main thread instantiates all, the threads step them, the main thread
 * frees them. The flight manoeuvres (thrust, alpha and bank commands change
 * over time) so that a mix-up between instances would show.
 */
#define _XOPEN_SOURCE 700
#include "fmi2_loader.h"

#include <math.h>
#include <pthread.h>

#define MAX_THREADS 64
static const double H = 0.01;

static fmi2_api g_f;
static pm_vars g_v;
static long g_steps;
static pthread_barrier_t g_start;

typedef struct {
    int index;
    fmi2Component c; /* round (b) */
    fmi2_log_sink sink;
    fmi2CallbackFunctions cb;
    double *traj; /* g_steps * PM_NOUT */
    int ok;
    int use_barrier;
} worker;

static fmi2Component make(worker *w) {
    char name[32];
    snprintf(name, sizeof name, "thread%d", w->index);
    fmi2Component c = g_f.fmi2Instantiate(name, fmi2CoSimulation, g_v.guid, "", &w->cb,
                                          fmi2False, fmi2False);
    if (c == NULL) return NULL;
    if (g_f.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
        g_f.fmi2EnterInitializationMode(c) != fmi2OK || g_f.fmi2ExitInitializationMode(c) != fmi2OK) {
        g_f.fmi2FreeInstance(c);
        return NULL;
    }
    return c;
}

/* Inputs as a function of the step index (a deterministic manoeuvre). */
static void inputs(long i, const double trim[2], double u[PM_NIN]) {
    double t = i * H;
    u[0] = trim[0] * (t < 5.0 ? 1.0 : 1.1);
    u[1] = 0.0;
    u[2] = 0.0;
    u[3] = 0.12;                               /* fuel flow [kg/s] */
    u[4] = trim[1] + (t < 10.0 ? 0.0 : 0.01);  /* alpha command */
    u[5] = t < 3.0 ? 0.0 : 0.3 * sin(0.2 * t); /* bank command */
}

static int fly(worker *w, fmi2Component c) {
    fmi2ValueReference trim_vr[2] = {g_v.trim_thrust, g_v.trim_alpha};
    double trim[2], u[PM_NIN];
    if (g_f.fmi2GetReal(c, trim_vr, 2, trim) != fmi2OK) return 0;
    for (long i = 0; i < g_steps; i++) {
        inputs(i, trim, u);
        if (g_f.fmi2SetReal(c, g_v.in, PM_NIN, u) != fmi2OK ||
            g_f.fmi2DoStep(c, i * H, H, fmi2True) != fmi2OK ||
            g_f.fmi2GetReal(c, g_v.out, PM_NOUT, w->traj + i * PM_NOUT) != fmi2OK) {
            printf("    %d: step %ld failed\n", w->index, i);
            return 0;
        }
    }
    return g_f.fmi2Terminate(c) == fmi2OK;
}

static void *thread_main(void *arg) {
    worker *w = (worker *)arg;
    if (w->use_barrier) pthread_barrier_wait(&g_start);
    fmi2Component c = w->c ? w->c : make(w);
    w->ok = c != NULL && fly(w, c);
    if (w->c == NULL && c != NULL) g_f.fmi2FreeInstance(c);
    return NULL;
}

static void init_worker(worker *w, int index) {
    memset(w, 0, sizeof *w);
    w->index = index;
    w->sink.echo = 1;
    fmi2CallbackFunctions cb = {fmi2_logger, calloc, free, NULL, &w->sink};
    memcpy(&w->cb, &cb, sizeof cb);
    w->traj = (double *)calloc((size_t)g_steps * PM_NOUT, sizeof(double));
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s <PointMass.so> [steps] [threads]\n", argv[0]);
        return 2;
    }
    g_steps = argc > 2 ? strtol(argv[2], NULL, 10) : 3000;
    int n = argc > 3 ? (int)strtol(argv[3], NULL, 10) : 4;
    if (g_steps < 1 || n < 1 || n > MAX_THREADS) return 2;
    setvbuf(stdout, NULL, _IOLBF, 0);

    void *h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (h == NULL || fmi2_resolve(h, &g_f, 0) != 0) {
        printf("FAIL load %s: %s\n", argv[1], h ? "missing functions" : dlerror());
        return 1;
    }
    char *xml = fmi2_xml_from_library(h);
    if (xml == NULL || !pm_vars_from_xml(xml, &g_v)) {
        printf("FAIL modelDescription\n");
        return 1;
    }
    free(xml);

    worker ref;
    init_worker(&ref, 0);
    thread_main(&ref);
    int failures = 0;
    printf("%s reference: one instance alone, %ld steps\n", ref.ok ? "PASS" : "FAIL", g_steps);
    if (!ref.ok) return 1;
    const double *last = ref.traj + (g_steps - 1) * PM_NOUT;
    printf("    at t = %.2f s: position %.3f %.3f %.3f, altitude %.3f m, airspeed %.3f m/s\n",
           g_steps * H, last[0], last[1], last[2], last[9], last[10]);

    static worker ws[MAX_THREADS];
    pthread_t th[MAX_THREADS];
    for (int round = 0; round < 2; round++) {
        pthread_barrier_init(&g_start, NULL, (unsigned)n);
        for (int i = 0; i < n; i++) {
            init_worker(&ws[i], i + 1);
            ws[i].use_barrier = 1;
            if (round == 1 && (ws[i].c = make(&ws[i])) == NULL) {
                printf("FAIL instantiate %d\n", i);
                return 1;
            }
        }
        for (int i = 0; i < n; i++)
            if (pthread_create(&th[i], NULL, thread_main, &ws[i]) != 0) {
                printf("FAIL pthread_create\n");
                return 1;
            }
        for (int i = 0; i < n; i++) pthread_join(th[i], NULL);
        pthread_barrier_destroy(&g_start);
        for (int i = 0; i < n; i++) {
            long first_diff = -1;
            for (long k = 0; k < g_steps && first_diff < 0; k++)
                if (memcmp(ws[i].traj + k * PM_NOUT, ref.traj + k * PM_NOUT,
                           PM_NOUT * sizeof(double)) != 0)
                    first_diff = k;
            int ok = ws[i].ok && first_diff < 0 && ws[i].sink.count == 0;
            if (!ok) failures++;
            printf("%s round %c thread %d: %ld steps x %d outputs bit-identical to the lone instance%s",
                   ok ? "PASS" : "FAIL", round ? 'b' : 'a', i + 1, g_steps, PM_NOUT,
                   ws[i].ok ? "" : " (a call failed)");
            if (first_diff >= 0) printf(" (first difference at step %ld)", first_diff);
            printf("\n");
            if (round == 1) g_f.fmi2FreeInstance(ws[i].c);
            free(ws[i].traj);
        }
    }
    printf("%d thread(s) x 2 rounds, %d failed\n", n, failures);
    free(ref.traj);
    dlclose(h);
    return failures == 0 ? 0 : 1;
}
