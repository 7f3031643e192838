/* A minimal FMI 2.0 co-simulation master in C (no Python in the host). */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args; va_start(args, message);
    fprintf(stderr, "[%s status %d] ", category ? category : "", status);
    vfprintf(stderr, message, args); fprintf(stderr, "\n"); va_end(args);
}

#define LOAD(f) f##TYPE *f = (f##TYPE *)dlsym(h, #f); if (!f) { fprintf(stderr, "no %s\n", #f); return 2; }

int main(int argc, char **argv) {
    /* argv: so-path resources-uri guid vr_speed vr_out n_steps */
    void *h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!h) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
    LOAD(fmi2Instantiate) LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode) LOAD(fmi2DoStep) LOAD(fmi2GetReal) LOAD(fmi2SetReal)
    LOAD(fmi2Terminate) LOAD(fmi2FreeInstance)
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("crane", fmi2CoSimulation, argv[3], argv[2], &cb,
                                      fmi2False, fmi2True);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 1; }
    fmi2ValueReference vin = atoi(argv[4]), vout = atoi(argv[5]);
    int n = atoi(argv[6]);
    if (fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) > fmi2Warning) return 1;
    if (fmi2EnterInitializationMode(c) > fmi2Warning) return 1;
    if (fmi2ExitInitializationMode(c) > fmi2Warning) return 1;
    double v = 0.5, x = 0;
    fmi2SetReal(c, &vin, 1, &v);
    for (int k = 0; k < n; k++) {
        fmi2Status s = fmi2DoStep(c, 0.1 * k, 0.1, fmi2True);
        if (s != fmi2OK) { printf("doStep status %d at step %d\n", s, k); break; }
    }
    fmi2GetReal(c, &vout, 1, &x);
    printf("payload_x %.12f\n", x);
    v = 99.0;  /* out of range */
    fmi2SetReal(c, &vin, 1, &v);
    printf("out-of-range doStep status %d\n", fmi2DoStep(c, 0.1 * n, 0.1, fmi2True));
    fmi2Terminate(c); fmi2FreeInstance(c);
    return 0;
}
