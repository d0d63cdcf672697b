/*
 * tiny_master.c: a minimal native FMI 2.0 Co-Simulation master for the
 * PointMass FMU, written against the standard's headers only.
 *
 *   gcc -std=c99 -Wall -Wextra -Werror -I<fmpy>/c-code tiny_master.c -ldl -o tiny_master
 *   ./tiny_master <fmu>/binaries/linux64/PointMass.so [<fmu>/modelDescription.xml]
 *
 * It dlopens the binary, resolves every fmi2 function of fmi2Functions.h into
 * the header's function-pointer types, reads the GUID and value references
 * from the modelDescription (the file if given, else the library's own
 * fmu_core_model_description_xml), and runs a short flight plus the checks
 * listed below. Each check prints PASS/FAIL; the exit code is 0 only if all
 * pass.
 */
#define _XOPEN_SOURCE 700
#include "fmi2_loader.h"

#include <limits.h>
#include <math.h>

static int g_checks = 0;
static int g_failures = 0;

#define CHECK(cond, ...)                                                       \
    do {                                                                       \
        int ok_ = (cond) ? 1 : 0;                                              \
        g_checks++;                                                            \
        if (!ok_) g_failures++;                                                \
        printf("%s ", ok_ ? "PASS" : "FAIL");                                  \
        printf(__VA_ARGS__);                                                   \
        printf("\n");                                                          \
        fflush(stdout);                                                        \
    } while (0)

static const double H = 0.01; /* communication step [s] */
static const int NSTEPS = 1000;

static int same_doubles(const double *a, const double *b, size_t n) {
    return memcmp(a, b, n * sizeof *a) == 0;
}

static int all_finite(const double *a, size_t n) {
    for (size_t i = 0; i < n; i++)
        if (!isfinite(a[i])) return 0;
    return 1;
}

/* Steps n times from t0; returns the number of fmi2OK steps. */
static int run_steps(const fmi2_api *f, fmi2Component c, double t0, int n) {
    int ok = 0;
    for (int i = 0; i < n; i++) {
        fmi2Status s = f->fmi2DoStep(c, t0 + i * H, H, fmi2True);
        if (s == fmi2OK) ok++;
        else {
            printf("    fmi2DoStep(t = %.17g) returned %s\n", t0 + i * H,
                   fmi2_status_name(s));
            break;
        }
    }
    return ok;
}

static double last_successful_time(const fmi2_api *f, fmi2Component c) {
    fmi2Real t = NAN;
    if (f->fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t) != fmi2OK) return NAN;
    return t;
}

/* <fmu>/resources as a file URI, from <fmu>/binaries/linux64/<id>.so. */
static void resource_uri(const char *so, char *out, size_t size) {
    char path[PATH_MAX];
    if (realpath(so, path) == NULL) {
        snprintf(path, sizeof path, "%s", so);
    }
    for (int up = 0; up < 3; up++) {
        char *slash = strrchr(path, '/');
        if (slash == NULL) break;
        *slash = '\0';
    }
    size_t n = strlen(path);
    snprintf(path + n, sizeof path - n, "/resources");
    fmi2_file_uri(path, out, size);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s <PointMass.so> [modelDescription.xml]\n", argv[0]);
        return 2;
    }
    const char *so = argv[1];
    setvbuf(stdout, NULL, _IOLBF, 0);

    /* ------------------------------------------------------------ loading */
    void *h = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    CHECK(h != NULL, "dlopen(%s)%s%s", so, h ? "" : ": ", h ? "" : dlerror());
    if (h == NULL) return 1;

    fmi2_api f;
    int missing = fmi2_resolve(h, &f, 1);
    CHECK(missing == 0, "dlsym resolved all %d fmi2 functions of fmi2Functions.h into their fmi2xxxTYPE pointers (%d missing)",
          fmi2_function_count(), missing);
    if (missing) return 1;

    char *xml_lib = fmi2_xml_from_library(h);
    CHECK(xml_lib != NULL, "fmu_core_model_description_xml gives the modelDescription (%zu bytes)",
          xml_lib ? strlen(xml_lib) : 0);
    char *xml_file = argc > 2 ? fmi2_read_file(argv[2]) : NULL;
    if (argc > 2) CHECK(xml_file != NULL, "read %s", argv[2]);
    const char *xml = xml_file ? xml_file : xml_lib;
    if (xml == NULL) return 1;

    pm_vars v;
    int have_vars = pm_vars_from_xml(xml, &v);
    CHECK(have_vars, "GUID %s and the value references of 6 inputs, 12 outputs, trimThrust, trimAlpha found in the XML",
          have_vars ? v.guid : "?");
    if (!have_vars) return 1;
    printf("    vr: thrust[1]=%u alphaCommand=%u position[1]=%u trimThrust=%u trimAlpha=%u\n",
           v.in[0], v.in[4], v.out[0], v.trim_thrust, v.trim_alpha);
    if (xml_file != NULL && xml_lib != NULL) {
        char guid_lib[128];
        int g = fmi2_xml_guid(xml_lib, guid_lib, sizeof guid_lib);
        CHECK(g && strcmp(guid_lib, v.guid) == 0,
              "the binary's own XML has the same GUID as the FMU's modelDescription.xml");
    }

    const char *platform = f.fmi2GetTypesPlatform();
    CHECK(platform && strcmp(platform, "default") == 0 && strcmp(platform, fmi2TypesPlatform) == 0,
          "fmi2GetTypesPlatform() == \"default\" (got \"%s\")", platform ? platform : "(NULL)");
    const char *version = f.fmi2GetVersion();
    CHECK(version && strcmp(version, "2.0") == 0 && strcmp(version, fmi2Version) == 0,
          "fmi2GetVersion() == \"2.0\" (got \"%s\")", version ? version : "(NULL)");

    char res[PATH_MAX * 3 + 16];
    resource_uri(so, res, sizeof res);
    printf("    fmuResourceLocation = %s\n", res);

    fmi2_log_sink sink;
    memset(&sink, 0, sizeof sink);
    sink.echo = 1;
    fmi2CallbackFunctions cb = {fmi2_logger, calloc, free, NULL, &sink};

    /* ---------------------------------------------------- wrong instantiation */
    fmi2Component bad = f.fmi2Instantiate("wrongGuid", fmi2CoSimulation,
                                          "{00000000-0000-0000-0000-000000000000}",
                                          res, &cb, fmi2False, fmi2False);
    CHECK(bad == NULL && sink.errors == 1,
          "fmi2Instantiate with a wrong GUID returns NULL and logs an error (%d error message(s))", sink.errors);
    if (bad) f.fmi2FreeInstance(bad);
    sink.errors = sink.count = 0;
    bad = f.fmi2Instantiate("modelExchange", fmi2ModelExchange, v.guid, res, &cb,
                            fmi2False, fmi2False);
    CHECK(bad == NULL && sink.errors == 1,
          "fmi2Instantiate as fmi2ModelExchange returns NULL and logs an error");
    if (bad) f.fmi2FreeInstance(bad);
    sink.errors = sink.count = 0;

    /* ------------------------------------------------------------ a flight */
    fmi2Component c = f.fmi2Instantiate("tiny", fmi2CoSimulation, v.guid, res, &cb,
                                        fmi2False, fmi2False);
    CHECK(c != NULL, "fmi2Instantiate(\"tiny\", fmi2CoSimulation, GUID from the XML)");
    if (c == NULL) return 1;
    CHECK(sink.count == 0, "no messages with logging off and a good resource location (%d)", sink.count);

    CHECK(f.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK,
          "fmi2SetupExperiment(start 0, no tolerance, no stop time) == fmi2OK");
    CHECK(f.fmi2EnterInitializationMode(c) == fmi2OK, "fmi2EnterInitializationMode == fmi2OK");
    CHECK(f.fmi2ExitInitializationMode(c) == fmi2OK, "fmi2ExitInitializationMode == fmi2OK");

    fmi2ValueReference trim_vr[2] = {v.trim_thrust, v.trim_alpha};
    double trim[2] = {NAN, NAN};
    fmi2Status s = f.fmi2GetReal(c, trim_vr, 2, trim);
    CHECK(s == fmi2OK && isfinite(trim[0]) && trim[0] > 0 && isfinite(trim[1]) && fabs(trim[1]) < 0.3,
          "fmi2GetReal(trimThrust, trimAlpha) == fmi2OK: %.6f N, %.6f rad", trim[0], trim[1]);

    double y0[PM_NOUT];
    CHECK(f.fmi2GetReal(c, v.out, PM_NOUT, y0) == fmi2OK && all_finite(y0, PM_NOUT),
          "fmi2GetReal(12 outputs) after initialization == fmi2OK");

    double u[PM_NIN] = {trim[0], 0.0, 0.0, 0.0, trim[1], 0.0};
    CHECK(f.fmi2SetReal(c, v.in, PM_NIN, u) == fmi2OK,
          "fmi2SetReal(6 inputs: thrust[1] = trimThrust, alphaCommand = trimAlpha, rest 0) == fmi2OK");

    int ok_steps = run_steps(&f, c, 0.0, NSTEPS);
    CHECK(ok_steps == NSTEPS, "%d fmi2DoStep calls of %.2f s returned fmi2OK (%d did)", NSTEPS, H, ok_steps);

    double y1[PM_NOUT];
    CHECK(f.fmi2GetReal(c, v.out, PM_NOUT, y1) == fmi2OK && all_finite(y1, PM_NOUT),
          "fmi2GetReal(12 outputs) at t = 10 s == fmi2OK");
    for (int i = 0; i < PM_NOUT; i++)
        printf("    %-20s %14.6f  (t = 0: %14.6f)\n", PM_OUTPUTS[i], y1[i], y0[i]);
    CHECK(fabs(y1[9] - y0[9]) < 1.0 && fabs(y1[10] - y0[10]) < 0.1,
          "trimmed flight: altitude %+.3g m and airspeed %+.3g m/s after 10 s", y1[9] - y0[9], y1[10] - y0[10]);
    CHECK(fabs(y1[0] - y0[0] - 10.0 * y0[10]) < 5.0, "north position advanced by V*t: %.3f m", y1[0] - y0[0]);

    double tl = last_successful_time(&f, c);
    CHECK(fabs(tl - NSTEPS * H) < 1e-9, "fmi2GetRealStatus(fmi2LastSuccessfulTime) == 10 (%.17g)", tl);
    fmi2Boolean terminated = 7;
    CHECK(f.fmi2GetBooleanStatus(c, fmi2Terminated, &terminated) == fmi2OK && terminated == fmi2False,
          "fmi2GetBooleanStatus(fmi2Terminated) == fmi2OK, fmi2False");
    fmi2Status step_status = fmi2Fatal;
    CHECK(f.fmi2GetStatus(c, fmi2DoStepStatus, &step_status) == fmi2OK && step_status == fmi2OK,
          "fmi2GetStatus(fmi2DoStepStatus) == fmi2OK, fmi2OK");

    /* ------------------------------------------------ FMU state round trip */
    fmi2FMUstate st = NULL;
    CHECK(f.fmi2GetFMUstate(c, &st) == fmi2OK && st != NULL, "fmi2GetFMUstate at t = 10 s");
    int ok_b = run_steps(&f, c, 10.0, 100);
    double yb[PM_NOUT], yr[PM_NOUT], yb2[PM_NOUT];
    f.fmi2GetReal(c, v.out, PM_NOUT, yb);
    CHECK(ok_b == 100 && !same_doubles(yb, y1, PM_NOUT), "100 more steps move the aircraft");
    CHECK(f.fmi2SetFMUstate(c, st) == fmi2OK, "fmi2SetFMUstate back to t = 10 s");
    CHECK(f.fmi2GetReal(c, v.out, PM_NOUT, yr) == fmi2OK && same_doubles(yr, y1, PM_NOUT),
          "outputs after fmi2SetFMUstate are bit-identical to those when the state was taken");
    tl = last_successful_time(&f, c);
    CHECK(tl == 10.0 || fabs(tl - 10.0) < 1e-9, "time restored too (last successful time %.17g)", tl);
    ok_b = run_steps(&f, c, 10.0, 100);
    f.fmi2GetReal(c, v.out, PM_NOUT, yb2);
    CHECK(ok_b == 100 && same_doubles(yb, yb2, PM_NOUT),
          "the same 100 steps from the restored state give bit-identical outputs");

    /* -------------------------------------------- serialize / deserialize */
    size_t nser = 0;
    CHECK(f.fmi2SerializedFMUstateSize(c, st, &nser) == fmi2OK && nser > 0,
          "fmi2SerializedFMUstateSize == fmi2OK (%zu bytes)", nser);
    fmi2Byte *bytes = (fmi2Byte *)malloc(nser ? nser : 1);
    CHECK(f.fmi2SerializeFMUstate(c, st, bytes, nser) == fmi2OK, "fmi2SerializeFMUstate == fmi2OK");
    sink.count = 0;
    CHECK(nser < 2 || f.fmi2SerializeFMUstate(c, st, bytes, nser - 1) == fmi2Error,
          "fmi2SerializeFMUstate with a too small size == fmi2Error");
    CHECK(f.fmi2FreeFMUstate(c, &st) == fmi2OK && st == NULL, "fmi2FreeFMUstate == fmi2OK and sets the pointer to NULL");
    fmi2FMUstate st2 = NULL;
    CHECK(f.fmi2DeSerializeFMUstate(c, bytes, nser, &st2) == fmi2OK && st2 != NULL,
          "fmi2DeSerializeFMUstate == fmi2OK");
    CHECK(f.fmi2SetFMUstate(c, st2) == fmi2OK, "fmi2SetFMUstate(deserialized state) == fmi2OK");
    CHECK(f.fmi2GetReal(c, v.out, PM_NOUT, yr) == fmi2OK && same_doubles(yr, y1, PM_NOUT),
          "outputs after the serialize/deserialize round trip are bit-identical");
    ok_b = run_steps(&f, c, 10.0, 100);
    f.fmi2GetReal(c, v.out, PM_NOUT, yb2);
    CHECK(ok_b == 100 && same_doubles(yb, yb2, PM_NOUT),
          "100 steps from the deserialized state give bit-identical outputs");
    bytes[0] = (fmi2Byte)(bytes[0] ^ 0x5a);
    fmi2FMUstate st3 = NULL;
    sink.count = 0;
    s = f.fmi2DeSerializeFMUstate(c, bytes, nser, &st3);
    CHECK(s == fmi2Error && st3 == NULL && sink.count > 0,
          "fmi2DeSerializeFMUstate of corrupted bytes == fmi2Error (got %s), logged", fmi2_status_name(s));
    if (st3) f.fmi2FreeFMUstate(c, &st3);
    free(bytes);
    CHECK(f.fmi2SetFMUstate(c, st2) == fmi2OK && f.fmi2FreeFMUstate(c, &st2) == fmi2OK,
          "back to t = 10 s; deserialized state freed");
    fmi2FMUstate null_state = NULL;
    CHECK(f.fmi2FreeFMUstate(c, &null_state) == fmi2OK, "fmi2FreeFMUstate(&NULL) == fmi2OK (ignored)");

    /* ---------------------------------------------------------- wrong calls */
    sink.count = sink.errors = 0;
    s = f.fmi2DoStep(c, 11.0, H, fmi2True);
    CHECK(s == fmi2Error && sink.errors == 1,
          "fmi2DoStep(currentCommunicationPoint = 11 while at 10) == fmi2Error (got %s) and the logger got a message", fmi2_status_name(s));
    printf("    last message: %s\n", sink.last);
    s = f.fmi2DoStep(c, 10.0, 0.0, fmi2True);
    CHECK(s == fmi2Error, "fmi2DoStep(h = 0) == fmi2Error (got %s)", fmi2_status_name(s));
    s = f.fmi2DoStep(c, 10.0, H, fmi2True);
    CHECK(s == fmi2OK, "a refused call leaves the instance usable: the right fmi2DoStep == fmi2OK (got %s)", fmi2_status_name(s));
    double t_now = 10.0 + H;

    fmi2ValueReference unknown = 999999u;
    double dummy[3] = {1.0, 2.0, 3.0};
    sink.count = 0;
    s = f.fmi2GetReal(c, &unknown, 1, dummy);
    CHECK(s == fmi2Error && sink.count > 0, "fmi2GetReal(unknown vr 999999) == fmi2Error (got %s), logged", fmi2_status_name(s));
    s = f.fmi2SetReal(c, &unknown, 1, dummy);
    CHECK(s == fmi2Error, "fmi2SetReal(unknown vr 999999) == fmi2Error (got %s)", fmi2_status_name(s));
    s = f.fmi2GetReal(c, NULL, 3, dummy);
    CHECK(s == fmi2Error, "fmi2GetReal(vr = NULL, nvr = 3) == fmi2Error (got %s)", fmi2_status_name(s));
    s = f.fmi2GetReal(c, v.out, 3, NULL);
    CHECK(s == fmi2Error, "fmi2GetReal(value = NULL, nvr = 3) == fmi2Error (got %s)", fmi2_status_name(s));
    s = f.fmi2SetReal(c, v.in, 2, NULL);
    CHECK(s == fmi2Error, "fmi2SetReal(value = NULL, nvr = 2) == fmi2Error (got %s)", fmi2_status_name(s));
    s = f.fmi2GetReal(c, NULL, 0, NULL);
    CHECK(s == fmi2OK, "fmi2GetReal(NULL, 0, NULL) == fmi2OK (nothing asked; got %s)", fmi2_status_name(s));
    s = f.fmi2SetReal(c, &v.out[0], 1, dummy);
    CHECK(s == fmi2Error, "fmi2SetReal of an output (position[1]) == fmi2Error (got %s)", fmi2_status_name(s));
    s = f.fmi2SetTime(c, 0.0);
    CHECK(s == fmi2Error, "a Model Exchange function (fmi2SetTime) == fmi2Error (got %s)", fmi2_status_name(s));
    s = f.fmi2CancelStep(c);
    CHECK(s == fmi2Error, "fmi2CancelStep with no pending step == fmi2Error (got %s)", fmi2_status_name(s));
    fmi2Integer order = 1;
    s = f.fmi2SetRealInputDerivatives(c, v.in, 1, &order, dummy);
    CHECK(s == fmi2Error, "fmi2SetRealInputDerivatives (canInterpolateInputs=false) == fmi2Error (got %s)", fmi2_status_name(s));
    s = f.fmi2DoStep(NULL, t_now, H, fmi2True);
    CHECK(s == fmi2Error, "fmi2DoStep(NULL instance) == fmi2Error (got %s)", fmi2_status_name(s));
    f.fmi2FreeInstance(NULL);
    CHECK(1, "fmi2FreeInstance(NULL) does not crash");

    /* directional derivative d altitude / d thrust[1]: finite (central FD) */
    double dv_known = 1.0, dv_unknown = NAN;
    s = f.fmi2GetDirectionalDerivative(c, &v.out[10], 1, &v.in[0], 1, &dv_known, &dv_unknown);
    CHECK(s == fmi2OK && isfinite(dv_unknown),
          "fmi2GetDirectionalDerivative(trueAirspeed wrt thrust[1]) == fmi2OK: %g", dv_unknown);

    s = f.fmi2DoStep(c, t_now, H, fmi2True);
    CHECK(s == fmi2OK, "still stepping after all refused calls (got %s)", fmi2_status_name(s));

    /* ----------------------------------------------------- debug logging */
    const char *cats_bad[1] = {"noSuchCategory"};
    sink.count = 0;
    s = f.fmi2SetDebugLogging(c, fmi2True, 1, cats_bad);
    CHECK(s == fmi2Error && sink.count > 0, "fmi2SetDebugLogging(unknown category) == fmi2Error (got %s), logged", fmi2_status_name(s));
    const char *cats_calls[1] = {"logCalls"};
    sink.count = 0;
    sink.echo = 0;
    s = f.fmi2SetDebugLogging(c, fmi2True, 1, cats_calls);
    fmi2Status s2 = f.fmi2GetReal(c, v.out, 1, dummy);
    sink.echo = 1;
    CHECK(s == fmi2OK && s2 == fmi2OK && sink.count > 0,
          "fmi2SetDebugLogging(on, {logCalls}) == fmi2OK; a call is then logged (%d messages: %s)", sink.count, sink.last);
    s = f.fmi2SetDebugLogging(c, fmi2False, 0, NULL);
    CHECK(s == fmi2OK, "fmi2SetDebugLogging(off, 0 categories) == fmi2OK");
    sink.count = 0;
    s = f.fmi2DoStep(c, 99.0, H, fmi2True);
    /* Our policy (fmu-core): "all categories off" switches the debug
     * categories only; warnings and errors still reach the logger, because
     * masters call fmi2SetDebugLogging(c, fmi2False, 0, NULL) right after
     * instantiation. Naming logStatusError explicitly does switch it off. */
    CHECK(s == fmi2Error && sink.count == 1,
          "after fmi2SetDebugLogging(off, 0 categories) an fmi2Error (%s) is still logged (%d)",
          fmi2_status_name(s), sink.count);
    const char *cats_err_off[1] = {"logStatusError"};
    s = f.fmi2SetDebugLogging(c, fmi2False, 1, cats_err_off);
    sink.count = 0;
    s2 = f.fmi2DoStep(c, 99.0, H, fmi2True);
    CHECK(s == fmi2OK && s2 == fmi2Error && sink.count == 0,
          "fmi2SetDebugLogging(off, {logStatusError}) silences error messages (%d)", sink.count);
    const char *cats_err[1] = {"logStatusError"};
    s = f.fmi2SetDebugLogging(c, fmi2True, 1, cats_err);
    sink.count = 0;
    s2 = f.fmi2DoStep(c, 99.0, H, fmi2True);
    CHECK(s == fmi2OK && s2 == fmi2Error && sink.count == 1,
          "fmi2SetDebugLogging(on, {logStatusError}) brings error messages back (%d)", sink.count);

    /* ---------------------------------------------------- terminate / reset */
    CHECK(f.fmi2Terminate(c) == fmi2OK, "fmi2Terminate == fmi2OK");
    CHECK(f.fmi2GetReal(c, v.out, PM_NOUT, yr) == fmi2OK, "fmi2GetReal after fmi2Terminate == fmi2OK");
    sink.errors = 0;
    s = f.fmi2DoStep(c, t_now + H, H, fmi2True);
    CHECK(s == fmi2Error && sink.errors == 1, "fmi2DoStep after fmi2Terminate == fmi2Error (got %s), logged", fmi2_status_name(s));
    CHECK(f.fmi2Reset(c) == fmi2OK, "fmi2Reset == fmi2OK");
    CHECK(f.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&
              f.fmi2EnterInitializationMode(c) == fmi2OK && f.fmi2ExitInitializationMode(c) == fmi2OK,
          "initialization again after fmi2Reset");
    CHECK(f.fmi2GetReal(c, v.out, PM_NOUT, yr) == fmi2OK && same_doubles(yr, y0, PM_NOUT),
          "after fmi2Reset the outputs are bit-identical to the first initialization's");
    CHECK(run_steps(&f, c, 0.0, 10) == 10 && f.fmi2Terminate(c) == fmi2OK, "10 steps and fmi2Terminate after reset");
    f.fmi2FreeInstance(c);
    CHECK(1, "fmi2FreeInstance");

    /* ------------------------------------------- a discarded step (V -> 0) */
    sink.count = sink.errors = 0;
    fmi2Component d = f.fmi2Instantiate("discard", fmi2CoSimulation, v.guid, res, &cb, fmi2False, fmi2False);
    CHECK(d != NULL && f.fmi2SetupExperiment(d, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&
              f.fmi2EnterInitializationMode(d) == fmi2OK && f.fmi2ExitInitializationMode(d) == fmi2OK,
          "second instance \"discard\" initialized");
    if (d != NULL) {
        fmi2FMUstate d0 = NULL;
        CHECK(f.fmi2GetFMUstate(d, &d0) == fmi2OK, "fmi2GetFMUstate at t = 0");
        double brake[1] = {-1.0e7}; /* thrust[1]: about -480 m/s2 */
        CHECK(f.fmi2SetReal(d, &v.in[0], 1, brake) == fmi2OK, "fmi2SetReal(thrust[1] = -1e7 N)");
        int k = 0;
        s = fmi2OK;
        for (; k < 1000 && s == fmi2OK; k++) s = f.fmi2DoStep(d, k * H, H, fmi2True);
        k--; /* the step that was not fmi2OK */
        CHECK(s == fmi2Discard && sink.count > 0 && sink.last_status == fmi2Discard,
              "fmi2DoStep from t = %.2f (airspeed would become <= 0) == fmi2Discard (got %s), logged: %s",
              k * H, fmi2_status_name(s), sink.last);
        tl = last_successful_time(&f, d);
        CHECK(fabs(tl - k * H) < 1e-9, "fmi2LastSuccessfulTime is the start of the discarded step (%.17g)", tl);
        fmi2Status ds = fmi2OK;
        s = f.fmi2GetStatus(d, fmi2DoStepStatus, &ds);
        CHECK(s == fmi2OK && ds == fmi2Discard, "fmi2GetStatus(fmi2DoStepStatus) == fmi2OK, fmi2Discard (got %s, %s)",
              fmi2_status_name(s), fmi2_status_name(ds));
        double vtas = NAN;
        CHECK(f.fmi2GetReal(d, &v.out[10], 1, &vtas) == fmi2OK && vtas > 0,
              "outputs after the discard are those of the last good step (airspeed %.3f m/s)", vtas);
        s = f.fmi2DoStep(d, k * H, H, fmi2True);
        CHECK(s == fmi2Error, "fmi2DoStep in state stepFailed == fmi2Error (got %s)", fmi2_status_name(s));
        CHECK(f.fmi2SetFMUstate(d, d0) == fmi2OK, "fmi2SetFMUstate(t = 0) after the discard");
        CHECK(f.fmi2SetReal(d, v.in, PM_NIN, u) == fmi2OK && run_steps(&f, d, 0.0, 10) == 10,
              "trim inputs and 10 steps from the restored state == fmi2OK");
        fmi2FMUstate reuse = d0;
        CHECK(f.fmi2GetFMUstate(d, &reuse) == fmi2OK && reuse != NULL,
              "fmi2GetFMUstate into an existing state (reuse)");
        f.fmi2GetReal(d, v.out, PM_NOUT, yb);
        run_steps(&f, d, 10 * H, 10);
        CHECK(f.fmi2SetFMUstate(d, reuse) == fmi2OK && f.fmi2GetReal(d, v.out, PM_NOUT, yr) == fmi2OK &&
                  same_doubles(yr, yb, PM_NOUT),
              "the reused state holds the newer snapshot");
        sink.errors = 0;
        fmi2FMUstate foreign = NULL;
        fmi2Component e = f.fmi2Instantiate("other", fmi2CoSimulation, v.guid, res, &cb, fmi2False, fmi2False);
        if (e != NULL && f.fmi2GetFMUstate(e, &foreign) == fmi2OK) {
            s = f.fmi2SetFMUstate(d, foreign);
            CHECK(s == fmi2Error && sink.errors == 1,
                  "fmi2SetFMUstate with another instance's state == fmi2Error (got %s), logged", fmi2_status_name(s));
            f.fmi2FreeFMUstate(e, &foreign);
        }
        if (e != NULL) f.fmi2FreeInstance(e);
        CHECK(f.fmi2FreeFMUstate(d, &reuse) == fmi2OK, "fmi2FreeFMUstate");
        CHECK(f.fmi2Terminate(d) == fmi2OK, "fmi2Terminate");
        f.fmi2FreeInstance(d);
    }

    /* ------------------------------------------------------ a NULL logger */
    fmi2CallbackFunctions quiet = {NULL, calloc, free, NULL, NULL};
    fmi2Component q = f.fmi2Instantiate("quiet", fmi2CoSimulation, "{wrong}", res, &quiet,
                                        fmi2False, fmi2True);
    CHECK(q == NULL, "NULL logger: fmi2Instantiate with a wrong GUID returns NULL without crashing");
    q = f.fmi2Instantiate("quiet", fmi2CoSimulation, v.guid, res, &quiet, fmi2False, fmi2True);
    CHECK(q != NULL, "NULL logger, loggingOn = true: fmi2Instantiate works");
    if (q != NULL) {
        int ok_q = f.fmi2SetupExperiment(q, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&
                   f.fmi2EnterInitializationMode(q) == fmi2OK && f.fmi2ExitInitializationMode(q) == fmi2OK &&
                   run_steps(&f, q, 0.0, 10) == 10;
        CHECK(ok_q, "NULL logger: initialization and 10 steps (debug logging on) == fmi2OK");
        s = f.fmi2DoStep(q, 5.0, H, fmi2True);
        fmi2Status s2 = f.fmi2GetReal(q, &unknown, 1, dummy);
        fmi2Status s3 = f.fmi2ExitInitializationMode(q);
        CHECK(s == fmi2Error && s2 == fmi2Error && s3 == fmi2Error,
              "NULL logger: wrong doStep / unknown vr / illegal call return fmi2Error (%s, %s, %s) without crashing",
              fmi2_status_name(s), fmi2_status_name(s2), fmi2_status_name(s3));
        f.fmi2FreeInstance(q);
    }

    /* ---------------------------------------------------------------- end */
    free(xml_lib);
    free(xml_file);
    CHECK(dlclose(h) == 0, "dlclose");
    printf("%d checks, %d failed\n", g_checks, g_failures);
    return g_failures == 0 ? 0 : 1;
}
