/*
 * portable_master.c: one FMI 2.0 co-simulation master, compiled twice: with
 * mingw-w64 for Windows (LoadLibrary/GetProcAddress, run under Wine) and
 * with gcc for Linux (dlopen/dlsym). Both runs read the same plan and print
 * every output as the hex bits of the double, so the two platforms' binaries
 * of one FMU can be compared to the last bit.
 *
 * Usage: portable_master <library> <plan-file>
 * Plan (text, one item a line, doubles as 16 hex digits of their bits):
 *   guid <GUID>
 *   resources <file: URI or empty>
 *   step <h-bits> <n>
 *   in <vr> ...            Real inputs set before every step
 *   out <vr> ...           Real outputs read after every step
 *   values <k> <bits> ...  input values for step k (one per `in` vr)
 *   panic <vr>             optional: a Boolean input that makes the model panic
 * Output: "y <k> <bits> ..." per step, "check <name> ok|FAIL ..." lines, and
 * exit code 0 only if every check passed.
 *
 * Compile with -I<fmpy>/c-code: "fmi2Functions.h" is the standard's header.
 */
#include <inttypes.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#ifdef _WIN32
#include <windows.h>
typedef HMODULE lib_t;
static lib_t lib_open(const char *p) { return LoadLibraryA(p); }
static void *lib_sym(lib_t l, const char *n) { return (void *)(intptr_t)GetProcAddress(l, n); }
static void lib_close(lib_t l) { FreeLibrary(l); }
#else
#include <dlfcn.h>
typedef void *lib_t;
static lib_t lib_open(const char *p) { return dlopen(p, RTLD_NOW | RTLD_LOCAL); }
static void *lib_sym(lib_t l, const char *n) { return dlsym(l, n); }
static void lib_close(lib_t l) { dlclose(l); }
#endif

#define MAXV 256

static int failures = 0;
static void check(int ok, const char *name, const char *fmt, ...) {
    va_list ap;
    printf("check %s %s", name, ok ? "ok" : "FAIL");
    va_start(ap, fmt);
    if (fmt && *fmt) {
        printf(" ");
        vprintf(fmt, ap);
    }
    va_end(ap);
    printf("\n");
    if (!ok) failures++;
}

/* The logger counts messages by status and keeps the last one. */
typedef struct {
    int count[6];
    char last[1024];
    int env_ok;
} Sink;
static Sink sink;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list ap;
    (void)name;
    (void)category;
    if (env == &sink) sink.env_ok = 1;
    if (status >= 0 && status < 6) sink.count[status]++;
    va_start(ap, message);
    vsnprintf(sink.last, sizeof sink.last, message, ap);
    va_end(ap);
}

static double from_bits(const char *hex) {
    uint64_t u = strtoull(hex, NULL, 16);
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

static uint64_t bits(double d) {
    uint64_t u;
    memcpy(&u, &d, sizeof u);
    return u;
}

#define RESOLVE(T, name)                                                                                 \
    T *name = (T *)lib_sym(lib, #name);                                                                  \
    if (!name) {                                                                                         \
        printf("check symbol-%s FAIL not exported\n", #name);                                           \
        return 2;                                                                                        \
    }

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s <library> <plan>\n", argv[0]);
        return 2;
    }
    FILE *plan = fopen(argv[2], "r");
    if (!plan) {
        fprintf(stderr, "cannot open %s\n", argv[2]);
        return 2;
    }
    static char guid[256], resources[4096];
    static unsigned in_vr[MAXV], out_vr[MAXV];
    static double values[20000][16];
    int n_in = 0, n_out = 0, n_steps = 0, panic_vr = -1;
    double h = 0.0;
    static char line[65536];
    while (fgets(line, sizeof line, plan)) {
        char *tok = strtok(line, " \r\n");
        if (!tok) continue;
        if (!strcmp(tok, "guid")) {
            char *g = strtok(NULL, " \r\n");
            snprintf(guid, sizeof guid, "%s", g ? g : "");
        } else if (!strcmp(tok, "resources")) {
            char *r = strtok(NULL, "\r\n");
            snprintf(resources, sizeof resources, "%s", r ? r : "");
        } else if (!strcmp(tok, "step")) {
            h = from_bits(strtok(NULL, " \r\n"));
            n_steps = atoi(strtok(NULL, " \r\n"));
        } else if (!strcmp(tok, "in")) {
            for (char *t; (t = strtok(NULL, " \r\n")) && n_in < MAXV;) in_vr[n_in++] = (unsigned)strtoul(t, NULL, 10);
        } else if (!strcmp(tok, "out")) {
            for (char *t; (t = strtok(NULL, " \r\n")) && n_out < MAXV;) out_vr[n_out++] = (unsigned)strtoul(t, NULL, 10);
        } else if (!strcmp(tok, "values")) {
            int k = atoi(strtok(NULL, " \r\n"));
            for (int i = 0; i < n_in && i < 16 && k < 20000; i++) values[k][i] = from_bits(strtok(NULL, " \r\n"));
        } else if (!strcmp(tok, "panic")) {
            panic_vr = atoi(strtok(NULL, " \r\n"));
        }
    }
    fclose(plan);
    if (n_steps > 20000 || n_in > 16) {
        fprintf(stderr, "plan too large\n");
        return 2;
    }

    lib_t lib = lib_open(argv[1]);
    if (!lib) {
        printf("check load FAIL cannot load %s\n", argv[1]);
        return 2;
    }
    RESOLVE(fmi2GetVersionTYPE, fmi2GetVersion)
    RESOLVE(fmi2GetTypesPlatformTYPE, fmi2GetTypesPlatform)
    RESOLVE(fmi2InstantiateTYPE, fmi2Instantiate)
    RESOLVE(fmi2FreeInstanceTYPE, fmi2FreeInstance)
    RESOLVE(fmi2SetupExperimentTYPE, fmi2SetupExperiment)
    RESOLVE(fmi2EnterInitializationModeTYPE, fmi2EnterInitializationMode)
    RESOLVE(fmi2ExitInitializationModeTYPE, fmi2ExitInitializationMode)
    RESOLVE(fmi2TerminateTYPE, fmi2Terminate)
    RESOLVE(fmi2SetRealTYPE, fmi2SetReal)
    RESOLVE(fmi2GetRealTYPE, fmi2GetReal)
    RESOLVE(fmi2SetBooleanTYPE, fmi2SetBoolean)
    RESOLVE(fmi2DoStepTYPE, fmi2DoStep)
    RESOLVE(fmi2GetFMUstateTYPE, fmi2GetFMUstate)
    RESOLVE(fmi2SetFMUstateTYPE, fmi2SetFMUstate)
    RESOLVE(fmi2FreeFMUstateTYPE, fmi2FreeFMUstate)
    RESOLVE(fmi2SerializedFMUstateSizeTYPE, fmi2SerializedFMUstateSize)
    RESOLVE(fmi2SerializeFMUstateTYPE, fmi2SerializeFMUstate)
    RESOLVE(fmi2DeSerializeFMUstateTYPE, fmi2DeSerializeFMUstate)
    RESOLVE(fmi2GetRealStatusTYPE, fmi2GetRealStatus)

    check(!strcmp(fmi2GetVersion(), "2.0"), "version", "%s", fmi2GetVersion());
    check(!strcmp(fmi2GetTypesPlatform(), "default"), "types-platform", "%s", fmi2GetTypesPlatform());

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, &sink};
    fmi2Component bad = fmi2Instantiate("bad", fmi2CoSimulation, "{not-the-guid}", resources, &cb, fmi2False, fmi2False);
    check(bad == NULL && sink.count[fmi2Error] == 1, "wrong-guid", "NULL and one error logged");

    fmi2Component c = fmi2Instantiate("portable", fmi2CoSimulation, guid, resources, &cb, fmi2False, fmi2False);
    check(c != NULL, "instantiate", "");
    if (!c) return 1;
    check(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "setup", "");
    check(fmi2EnterInitializationMode(c) == fmi2OK, "enter-init", "");
    check(fmi2ExitInitializationMode(c) == fmi2OK, "exit-init", "");

    static double y[MAXV];
    fmi2FMUstate mid = NULL;
    static double y_mid_end[MAXV];
    int half = n_steps / 2;
    double t = 0.0;
    for (int k = 0; k < n_steps; k++) {
        if (k == half) check(fmi2GetFMUstate(c, &mid) == fmi2OK, "get-state", "");
        if (n_in && fmi2SetReal(c, in_vr, (size_t)n_in, values[k]) != fmi2OK) {
            check(0, "set", "k=%d: %s", k, sink.last);
            return 1;
        }
        fmi2Status s = fmi2DoStep(c, t, h, fmi2True);
        if (s != fmi2OK) {
            check(0, "step", "k=%d status %d: %s", k, (int)s, sink.last);
            return 1;
        }
        t = (k + 1) * h;
        if (fmi2GetReal(c, out_vr, (size_t)n_out, y) != fmi2OK) {
            check(0, "get", "k=%d: %s", k, sink.last);
            return 1;
        }
        printf("y %d", k);
        for (int i = 0; i < n_out; i++) printf(" %016" PRIx64, bits(y[i]));
        printf("\n");
    }
    memcpy(y_mid_end, y, sizeof y);

    /* Restore the mid-run state and fly the second half again: same bits. */
    check(fmi2SetFMUstate(c, mid) == fmi2OK, "set-state", "");
    t = half * h;
    for (int k = half; k < n_steps; k++) {
        fmi2SetReal(c, in_vr, (size_t)n_in, values[k]);
        fmi2DoStep(c, t, h, fmi2True);
        t = (k + 1) * h;
    }
    fmi2GetReal(c, out_vr, (size_t)n_out, y);
    check(!memcmp(y, y_mid_end, sizeof(double) * n_out), "state-replay", "bit-identical after set-state");

    /* Serialize the mid state, deserialize it, replay again. */
    size_t size = 0;
    check(fmi2SerializedFMUstateSize(c, mid, &size) == fmi2OK && size > 0, "state-size", "%u bytes", (unsigned)size);
    fmi2Byte *buf = malloc(size);
    check(fmi2SerializeFMUstate(c, mid, buf, size) == fmi2OK, "serialize", "");
    fmi2FMUstate back = NULL;
    check(fmi2DeSerializeFMUstate(c, buf, size, &back) == fmi2OK, "deserialize", "");
    buf[size / 2] ^= 0x10;
    fmi2FMUstate broken = NULL;
    check(fmi2DeSerializeFMUstate(c, buf, size, &broken) == fmi2Error && broken == NULL, "deserialize-corrupt",
          "rejected: %s", sink.last);
    check(fmi2SetFMUstate(c, back) == fmi2OK, "set-deserialized", "");
    t = half * h;
    for (int k = half; k < n_steps; k++) {
        fmi2SetReal(c, in_vr, (size_t)n_in, values[k]);
        fmi2DoStep(c, t, h, fmi2True);
        t = (k + 1) * h;
    }
    fmi2GetReal(c, out_vr, (size_t)n_out, y);
    check(!memcmp(y, y_mid_end, sizeof(double) * n_out), "serialized-replay", "bit-identical");
    free(buf);
    fmi2FreeFMUstate(c, &back);
    fmi2FreeFMUstate(c, &mid);

    /* A rejected call: wrong communication point. */
    int errors_before = sink.count[fmi2Error];
    check(fmi2DoStep(c, t + 1.0, h, fmi2True) == fmi2Error && sink.count[fmi2Error] == errors_before + 1,
          "wrong-time", "%s", sink.last);
    double last = -1.0;
    check(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &last) == fmi2OK && last == t, "last-successful-time", "");

    if (panic_vr >= 0) {
        /* The model panics on purpose: the runtime must answer fmi2Fatal and log why. */
        fmi2ValueReference pv = (fmi2ValueReference)panic_vr;
        fmi2Boolean on = fmi2True;
        fmi2SetBoolean(c, &pv, 1, &on);
        int fatal_before = sink.count[fmi2Fatal];
        fmi2Status s = fmi2DoStep(c, t, h, fmi2True);
        check(s == fmi2Fatal && sink.count[fmi2Fatal] == fatal_before + 1 && strstr(sink.last, "panic"), "panic-fatal",
              "status %d: %s", (int)s, sink.last);
        check(fmi2DoStep(c, t, h, fmi2True) == fmi2Error, "after-fatal", "");
    } else {
        check(fmi2Terminate(c) == fmi2OK, "terminate", "");
    }
    check(sink.env_ok, "component-environment", "the logger got our pointer back");
    fmi2FreeInstance(c);
    lib_close(lib);
    printf("failures %d\n", failures);
    return failures ? 1 : 0;
}
