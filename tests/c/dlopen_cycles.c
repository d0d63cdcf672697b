/*
 * dlopen_cycles.c: load and unload the FMU binary many times, the way masters
 * such as libcosim do once per instance, with threads in the mix.
 *
 *   gcc -std=c99 -Wall -Wextra -Werror -I<fmpy>/c-code dlopen_cycles.c -ldl -lm -pthread
 *   ./dlopen_cycles <PointMass.so> [cycles = 2000]
 *
 * Each cycle: dlopen -> resolve all fmi2 functions -> instantiate -> a few
 * steps -> free -> dlclose, in one of four variants (cycle % 4):
 *   0  everything on the main thread;
 *   1  everything on a second thread, joined before dlclose;
 *   2  everything on a second thread that exits only AFTER dlclose: its
 *      thread-local destructors (if the library registered any) run after
 *      the library was closed, the known crash of unloaded Rust cdylibs;
 *   3  instantiated on the main thread, stepped on a second thread, freed on
 *      the main thread.
 * Every cycle must give bit-identical outputs. Exit code 0 only if all do.
 */
#define _XOPEN_SOURCE 700
#include "fmi2_loader.h"

#include <math.h>
#include <pthread.h>

#define STEPS 5
static const double H = 0.01;

typedef struct {
    const fmi2_api *f;
    const pm_vars *v;
    fmi2Component c;  /* variant 3: made by the main thread */
    int make_instance; /* instantiate and free on this thread */
    int ok;
    double y[PM_NOUT];
    pthread_barrier_t *linger; /* variant 2: wait here twice before exiting */
} job;

static fmi2_log_sink g_sink; /* only one thread uses the FMU at a time */
static fmi2CallbackFunctions g_cb = {fmi2_logger, calloc, free, NULL, &g_sink};

static fmi2Component make(const fmi2_api *f, const pm_vars *v) {
    fmi2Component c = f->fmi2Instantiate("cycle", fmi2CoSimulation, v->guid, "", &g_cb,
                                         fmi2False, fmi2False);
    if (c == NULL) return NULL;
    if (f->fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
        f->fmi2EnterInitializationMode(c) != fmi2OK || f->fmi2ExitInitializationMode(c) != fmi2OK) {
        f->fmi2FreeInstance(c);
        return NULL;
    }
    return c;
}

/* Sets trimmed inputs and steps; 1 on success. */
static int fly(const fmi2_api *f, const pm_vars *v, fmi2Component c, double *y) {
    fmi2ValueReference trim_vr[2] = {v->trim_thrust, v->trim_alpha};
    double trim[2];
    if (f->fmi2GetReal(c, trim_vr, 2, trim) != fmi2OK) return 0;
    double u[PM_NIN] = {trim[0], 0.0, 0.0, 0.0, trim[1], 0.05};
    if (f->fmi2SetReal(c, v->in, PM_NIN, u) != fmi2OK) return 0;
    for (int i = 0; i < STEPS; i++)
        if (f->fmi2DoStep(c, i * H, H, fmi2True) != fmi2OK) return 0;
    return f->fmi2GetReal(c, v->out, PM_NOUT, y) == fmi2OK &&
           f->fmi2Terminate(c) == fmi2OK;
}

static void work(job *j) {
    fmi2Component c = j->make_instance ? make(j->f, j->v) : j->c;
    j->ok = c != NULL && fly(j->f, j->v, c, j->y);
    if (j->make_instance && c != NULL) j->f->fmi2FreeInstance(c);
}

static void *thread_main(void *arg) {
    job *j = (job *)arg;
    work(j);
    if (j->linger != NULL) {
        pthread_barrier_wait(j->linger); /* work done: main may dlclose */
        pthread_barrier_wait(j->linger); /* main has dlclosed: now exit */
    }
    return NULL;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s <PointMass.so> [cycles]\n", argv[0]);
        return 2;
    }
    const char *so = argv[1];
    long cycles = argc > 2 ? strtol(argv[2], NULL, 10) : 2000;
    g_sink.echo = 1;
    setvbuf(stdout, NULL, _IOLBF, 0);

    double ref[PM_NOUT];
    pm_vars v;
    int failures = 0, resident = -1;
    long done[4] = {0, 0, 0, 0};
    for (long cycle = 0; cycle < cycles; cycle++) {
        int variant = (int)(cycle % 4);
        void *h = dlopen(so, RTLD_NOW | RTLD_LOCAL);
        if (h == NULL) {
            printf("FAIL cycle %ld: dlopen: %s\n", cycle, dlerror());
            return 1;
        }
        fmi2_api f;
        if (fmi2_resolve(h, &f, 0) != 0) {
            printf("FAIL cycle %ld: not all fmi2 functions resolved\n", cycle);
            return 1;
        }
        if (cycle % 100 == 0) { /* re-read the XML now and then */
            char *xml = fmi2_xml_from_library(h);
            pm_vars nv;
            if (xml == NULL || !pm_vars_from_xml(xml, &nv) ||
                (cycle > 0 && memcmp(&nv, &v, sizeof v) != 0)) {
                printf("FAIL cycle %ld: modelDescription XML missing or changed\n", cycle);
                return 1;
            }
            v = nv;
            free(xml);
        }

        job j;
        memset(&j, 0, sizeof j);
        j.f = &f;
        j.v = &v;
        j.make_instance = variant != 3;
        pthread_t th;
        pthread_barrier_t linger;
        int rc = 0;
        switch (variant) {
        case 0:
            work(&j);
            break;
        case 1:
            rc = pthread_create(&th, NULL, thread_main, &j);
            if (rc == 0) rc = pthread_join(th, NULL);
            break;
        case 2:
            pthread_barrier_init(&linger, NULL, 2);
            j.linger = &linger;
            rc = pthread_create(&th, NULL, thread_main, &j);
            if (rc == 0) pthread_barrier_wait(&linger);
            break;
        case 3:
            j.c = make(&f, &v);
            if (j.c != NULL) {
                rc = pthread_create(&th, NULL, thread_main, &j);
                if (rc == 0) rc = pthread_join(th, NULL);
                f.fmi2FreeInstance(j.c);
            }
            break;
        }
        if (rc != 0) {
            printf("FAIL cycle %ld: pthread error %d\n", cycle, rc);
            return 1;
        }
        int ok = j.ok;
        if (ok && cycle == 0) memcpy(ref, j.y, sizeof ref);
        if (ok && memcmp(ref, j.y, sizeof ref) != 0) {
            printf("FAIL cycle %ld (variant %d): outputs differ from cycle 0\n", cycle, variant);
            ok = 0;
        }
        if (dlclose(h) != 0) {
            printf("FAIL cycle %ld: dlclose: %s\n", cycle, dlerror());
            ok = 0;
        }
        if (variant == 2) { /* let the thread exit after dlclose */
            pthread_barrier_wait(&linger);
            pthread_join(th, NULL);
            pthread_barrier_destroy(&linger);
        }
        if (cycle == 0) {
            void *again = dlopen(so, RTLD_NOW | RTLD_NOLOAD);
            resident = again != NULL;
            if (again) dlclose(again);
        }
        if (!ok) {
            printf("FAIL cycle %ld (variant %d)\n", cycle, variant);
            if (++failures > 10) break;
        } else {
            done[variant]++;
        }
    }
    printf("%s %ld dlopen/instantiate/%d steps/free/dlclose cycles: %ld main-thread, "
           "%ld on a joined thread, %ld on a thread exiting after dlclose, "
           "%ld instantiated on main and stepped on a thread\n",
           failures ? "FAIL" : "PASS", cycles, STEPS, done[0], done[1], done[2], done[3]);
    printf("%s the library stays resident after dlclose (-z nodelete): %s\n",
           resident == 1 ? "PASS" : "FAIL", resident == 1 ? "yes" : "no");
    printf("    position after %d steps: %.17g %.17g %.17g\n", STEPS, ref[0], ref[1], ref[2]);
    if (g_sink.count) printf("FAIL the FMU logged %d message(s)\n", g_sink.count);
    return failures == 0 && resident == 1 && g_sink.count == 0 ? 0 : 1;
}
