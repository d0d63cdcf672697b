/*
 * fmi2_loader.h: the small header-only FMI 2.0 master toolkit shared by the
 * native test masters (tests/c/) and the benchmark (scripts/bench/).
 *
 * - Resolves EVERY function of the FMI 2.0 standard header by name with
 *   dlsym, into the header's own function-pointer types (fmi2GetRealTYPE*,
 *   ...). Compile with -I<fmpy>/c-code so that "fmi2Functions.h" is the
 *   standard's header (shipped with fmpy; never copied into this repository).
 * - Reads the modelDescription XML (from a file, or from the library's
 *   exported `fmu_core_model_description_xml`) and finds the GUID and the
 *   value references by variable name: nothing is hard-coded.
 * - A printf-style logger (the FMI logger is variadic) that records messages.
 *
 * Everything is `static` (FMI2_HELPER): include it in one translation unit.
 */
#ifndef FMI2_LOADER_H
#define FMI2_LOADER_H

#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

/* Not every program uses every helper. */
#if defined(__GNUC__)
#define FMI2_HELPER static __attribute__((unused))
#else
#define FMI2_HELPER static
#endif

/* Every function declared by fmi2Functions.h (FMI 2.0): 25 common, 10 Model
 * Exchange, 9 Co-Simulation. */
#define FMI2_ALL_FUNCTIONS(X)                                                  \
    X(fmi2GetTypesPlatform)                                                    \
    X(fmi2GetVersion)                                                          \
    X(fmi2SetDebugLogging)                                                     \
    X(fmi2Instantiate)                                                         \
    X(fmi2FreeInstance)                                                        \
    X(fmi2SetupExperiment)                                                     \
    X(fmi2EnterInitializationMode)                                             \
    X(fmi2ExitInitializationMode)                                              \
    X(fmi2Terminate)                                                           \
    X(fmi2Reset)                                                               \
    X(fmi2GetReal)                                                             \
    X(fmi2GetInteger)                                                          \
    X(fmi2GetBoolean)                                                          \
    X(fmi2GetString)                                                           \
    X(fmi2SetReal)                                                             \
    X(fmi2SetInteger)                                                          \
    X(fmi2SetBoolean)                                                          \
    X(fmi2SetString)                                                           \
    X(fmi2GetFMUstate)                                                         \
    X(fmi2SetFMUstate)                                                         \
    X(fmi2FreeFMUstate)                                                        \
    X(fmi2SerializedFMUstateSize)                                              \
    X(fmi2SerializeFMUstate)                                                   \
    X(fmi2DeSerializeFMUstate)                                                 \
    X(fmi2GetDirectionalDerivative)                                            \
    X(fmi2EnterEventMode)                                                      \
    X(fmi2NewDiscreteStates)                                                   \
    X(fmi2EnterContinuousTimeMode)                                             \
    X(fmi2CompletedIntegratorStep)                                             \
    X(fmi2SetTime)                                                             \
    X(fmi2SetContinuousStates)                                                 \
    X(fmi2GetDerivatives)                                                      \
    X(fmi2GetEventIndicators)                                                  \
    X(fmi2GetContinuousStates)                                                 \
    X(fmi2GetNominalsOfContinuousStates)                                       \
    X(fmi2SetRealInputDerivatives)                                             \
    X(fmi2GetRealOutputDerivatives)                                            \
    X(fmi2DoStep)                                                              \
    X(fmi2CancelStep)                                                          \
    X(fmi2GetStatus)                                                           \
    X(fmi2GetRealStatus)                                                       \
    X(fmi2GetIntegerStatus)                                                    \
    X(fmi2GetBooleanStatus)                                                    \
    X(fmi2GetStringStatus)

/* One pointer per function, typed with the standard's fmi2xxxTYPE. (Struct
 * members live in their own name space, so they may carry the functions'
 * names although fmi2Functions.h also declares those as functions.) */
typedef struct {
    void *handle;
#define FMI2_MEMBER(name) name##TYPE *name;
    FMI2_ALL_FUNCTIONS(FMI2_MEMBER)
#undef FMI2_MEMBER
} fmi2_api;

/* The library's extra export: the modelDescription XML. */
typedef size_t fmu_core_xml_fn(char *buf, size_t size);

/* Resolves all functions of `handle` into `api`. Returns the number of
 * functions that could NOT be resolved (printing their names), 0 if all are
 * there. */
FMI2_HELPER int fmi2_resolve(void *handle, fmi2_api *api, int verbose) {
    int missing = 0;
    memset(api, 0, sizeof *api);
    api->handle = handle;
#define FMI2_RESOLVE(name)                                                     \
    api->name = (name##TYPE *)dlsym(handle, #name);                            \
    if (api->name == NULL) {                                                   \
        missing++;                                                             \
        fprintf(stderr, "dlsym(%s) failed: %s\n", #name, dlerror());           \
    } else if (verbose > 1) {                                                  \
        printf("    resolved %s\n", #name);                                    \
    }
    FMI2_ALL_FUNCTIONS(FMI2_RESOLVE)
#undef FMI2_RESOLVE
    return missing;
}

FMI2_HELPER int fmi2_function_count(void) {
    int n = 0;
#define FMI2_COUNT(name) n++;
    FMI2_ALL_FUNCTIONS(FMI2_COUNT)
#undef FMI2_COUNT
    return n;
}

/* ------------------------------------------------------------------ logger */

#define FMI2_LOG_TEXT 2048

/* Passed as componentEnvironment; one per instance (not shared by threads). */
typedef struct {
    int count;              /* messages received */
    int errors;             /* of them with status >= fmi2Error */
    fmi2Status last_status; /* of the last message */
    char last[FMI2_LOG_TEXT];
    int echo; /* print each message to stdout */
} fmi2_log_sink;

FMI2_HELPER const char *fmi2_status_name(fmi2Status s) {
    switch (s) {
    case fmi2OK: return "OK";
    case fmi2Warning: return "Warning";
    case fmi2Discard: return "Discard";
    case fmi2Error: return "Error";
    case fmi2Fatal: return "Fatal";
    case fmi2Pending: return "Pending";
    }
    return "?";
}

/* The FMI logger is variadic (printf-style): format with vsnprintf. */
FMI2_HELPER void fmi2_logger(fmi2ComponentEnvironment env, fmi2String instance,
                        fmi2Status status, fmi2String category,
                        fmi2String message, ...) {
    char text[FMI2_LOG_TEXT];
    va_list ap;
    va_start(ap, message);
    if (message != NULL) {
        vsnprintf(text, sizeof text, message, ap);
    } else {
        snprintf(text, sizeof text, "(NULL message)");
    }
    va_end(ap);
    fmi2_log_sink *sink = (fmi2_log_sink *)env;
    if (sink != NULL) {
        sink->count++;
        if (status >= fmi2Error) sink->errors++;
        sink->last_status = status;
        memcpy(sink->last, text, sizeof text);
    }
    if (sink == NULL || sink->echo) {
        printf("    [log] %s %s %s: %s\n", instance ? instance : "(NULL)",
               fmi2_status_name(status), category ? category : "(NULL)", text);
        fflush(stdout);
    }
}

/* ------------------------------------------------------------------ XML */

/* The whole file, NUL-terminated; NULL on failure. */
FMI2_HELPER char *fmi2_read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (f == NULL) return NULL;
    if (fseek(f, 0, SEEK_END) != 0) { fclose(f); return NULL; }
    long n = ftell(f);
    if (n < 0 || fseek(f, 0, SEEK_SET) != 0) { fclose(f); return NULL; }
    char *buf = (char *)malloc((size_t)n + 1);
    if (buf != NULL && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    if (buf != NULL) buf[n] = '\0';
    fclose(f);
    return buf;
}

/* The XML the library describes itself with; NULL if it does not export
 * fmu_core_model_description_xml or that fails. */
FMI2_HELPER char *fmi2_xml_from_library(void *handle) {
    fmu_core_xml_fn *f =
        (fmu_core_xml_fn *)dlsym(handle, "fmu_core_model_description_xml");
    if (f == NULL) return NULL;
    size_t n = f(NULL, 0);
    if (n == 0) return NULL;
    char *buf = (char *)malloc(n);
    if (buf == NULL) return NULL;
    if (f(buf, n) != n || buf[n - 1] != '\0') {
        free(buf);
        return NULL;
    }
    return buf;
}

/* Copies the value of attribute `attr` inside the tag that starts at `tag`
 * (up to its '>') into out; returns 1 if found. */
FMI2_HELPER int fmi2_tag_attr(const char *tag, const char *attr, char *out,
                         size_t size) {
    const char *end = strchr(tag, '>');
    size_t alen = strlen(attr);
    if (end == NULL) return 0;
    for (const char *p = tag; p < end; p++) {
        if ((*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') &&
            strncmp(p + 1, attr, alen) == 0 && p[1 + alen] == '=' &&
            p[2 + alen] == '"') {
            const char *v = p + 3 + alen;
            const char *q = strchr(v, '"');
            if (q == NULL || q > end) return 0;
            size_t n = (size_t)(q - v);
            if (n + 1 > size) return 0;
            memcpy(out, v, n);
            out[n] = '\0';
            return 1;
        }
    }
    return 0;
}

/* The GUID (attribute of <fmiModelDescription>); 1 if found. */
FMI2_HELPER int fmi2_xml_guid(const char *xml, char *out, size_t size) {
    const char *tag = strstr(xml, "<fmiModelDescription");
    return tag != NULL && fmi2_tag_attr(tag, "guid", out, size);
}

/* The value reference of the variable `name`, and (if type != NULL) its base
 * type's element name ("Real", "Integer", ...). Returns 1 if found. Scans each
 * <ScalarVariable ...> tag, so the attribute order does not matter. */
FMI2_HELPER int fmi2_xml_vr(const char *xml, const char *name,
                       fmi2ValueReference *vr, char *type, size_t tsize) {
    char buf[256];
    for (const char *p = strstr(xml, "<ScalarVariable"); p != NULL;
         p = strstr(p + 1, "<ScalarVariable")) {
        if (!fmi2_tag_attr(p, "name", buf, sizeof buf) || strcmp(buf, name) != 0)
            continue;
        if (!fmi2_tag_attr(p, "valueReference", buf, sizeof buf)) return 0;
        char *e;
        unsigned long v = strtoul(buf, &e, 10);
        if (*e != '\0' || e == buf) return 0;
        *vr = (fmi2ValueReference)v;
        if (type != NULL) {
            const char *t = strchr(p, '>');
            t = t ? strchr(t, '<') : NULL;
            size_t n = 0;
            if (t != NULL) {
                t++;
                while (t[n] && t[n] != ' ' && t[n] != '/' && t[n] != '>') n++;
            }
            if (n + 1 > tsize) n = 0;
            memcpy(type, t ? t : "", n);
            type[n] = '\0';
        }
        return 1;
    }
    return 0;
}

/* Like fmi2_xml_vr for a Real variable; prints and returns 0 when missing or
 * not a Real. */
FMI2_HELPER int fmi2_xml_real_vr(const char *xml, const char *name,
                            fmi2ValueReference *vr) {
    char type[32];
    if (!fmi2_xml_vr(xml, name, vr, type, sizeof type)) {
        fprintf(stderr, "variable '%s' not found in the modelDescription\n",
                name);
        return 0;
    }
    if (strcmp(type, "Real") != 0) {
        fprintf(stderr, "variable '%s' is a %s, not a Real\n", name, type);
        return 0;
    }
    return 1;
}

/* file:// URI of `dir` (absolute), percent-encoding what is not unreserved. */
FMI2_HELPER void fmi2_file_uri(const char *dir, char *out, size_t size) {
    static const char hex[] = "0123456789ABCDEF";
    size_t n = 0;
    const char *prefix = "file://";
    for (const char *p = prefix; *p && n + 1 < size; p++) out[n++] = *p;
    for (const unsigned char *p = (const unsigned char *)dir; *p; p++) {
        int plain = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                    (*p >= '0' && *p <= '9') || strchr("-._~/", *p) != NULL;
        if (plain) {
            if (n + 1 >= size) break;
            out[n++] = (char)*p;
        } else {
            if (n + 3 >= size) break;
            out[n++] = '%';
            out[n++] = hex[*p >> 4];
            out[n++] = hex[*p & 15];
        }
    }
    out[n] = '\0';
}

/* The PointMass interface every master here uses: 6 inputs, the first 12
 * outputs, the two calculated trim parameters. */
#define PM_NIN 6
#define PM_NOUT 12
FMI2_HELPER const char *const PM_INPUTS[PM_NIN] = {
    "thrust[1]", "thrust[2]", "thrust[3]",
    "fuelFlow",  "alphaCommand", "bankAngleCommand"};
FMI2_HELPER const char *const PM_OUTPUTS[PM_NOUT] = {
    "position[1]", "position[2]",     "position[3]",
    "velocity[1]", "velocity[2]",     "velocity[3]",
    "acceleration[1]", "acceleration[2]", "acceleration[3]",
    "altitude",    "trueAirspeed",    "calibratedAirspeed"};

typedef struct {
    char guid[128];
    fmi2ValueReference in[PM_NIN];
    fmi2ValueReference out[PM_NOUT];
    fmi2ValueReference trim_thrust, trim_alpha;
} pm_vars;

/* Fills `v` from the XML; 1 on success. */
FMI2_HELPER int pm_vars_from_xml(const char *xml, pm_vars *v) {
    memset(v, 0, sizeof *v); /* comparable with memcmp */
    int ok = fmi2_xml_guid(xml, v->guid, sizeof v->guid);
    if (!ok) fprintf(stderr, "no guid in the modelDescription\n");
    for (int i = 0; i < PM_NIN; i++) ok &= fmi2_xml_real_vr(xml, PM_INPUTS[i], &v->in[i]);
    for (int i = 0; i < PM_NOUT; i++) ok &= fmi2_xml_real_vr(xml, PM_OUTPUTS[i], &v->out[i]);
    ok &= fmi2_xml_real_vr(xml, "trimThrust", &v->trim_thrust);
    ok &= fmi2_xml_real_vr(xml, "trimAlpha", &v->trim_alpha);
    return ok;
}

#endif /* FMI2_LOADER_H */
