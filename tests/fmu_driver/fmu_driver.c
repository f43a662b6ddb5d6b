/* A minimal FMI 2.0 importer for the portability tests, compiled for Linux and (with mingw-w64) for
 * Windows, so that the same loop runs both binaries of one FMU: it loads the binary (dlopen or
 * LoadLibrary), instantiates it and either integrates Model Exchange with classical Runge-Kutta at a
 * fixed step, or calls fmi2DoStep (Co-Simulation), printing "t x..." (%.17g) after every step.
 *
 * usage: fmu_driver BINARY RESOURCE_URI GUID me|cs STEP STEPS VR...
 *   VR...  value references of the variables printed (the continuous states in ME, in their order) */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#ifdef _WIN32
#include <windows.h>
static void *load(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol(void *library, const char *name) { return (void *)GetProcAddress((HMODULE)library, name); }
#else
#include <dlfcn.h>
static void *load(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *library, const char *name) { return dlsym(library, name); }
#endif

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
  (void)env;
  va_list args;
  va_start(args, message);
  fprintf(stderr, "[%s %d %s] ", instance, (int)status, category);
  vfprintf(stderr, message, args);
  fputc('\n', stderr);
  va_end(args);
}

static void *library;
static void *function(const char *name) {
  void *f = symbol(library, name);
  if (!f) {
    fprintf(stderr, "the binary has no %s\n", name);
    exit(3);
  }
  return f;
}
#define FMI(name) ((name##TYPE *)function(#name))
#define CHECK(call)                                       \
  do {                                                    \
    if ((call) > fmi2Warning) {                           \
      fprintf(stderr, "%s failed\n", #call);              \
      exit(4);                                            \
    }                                                     \
  } while (0)

int main(int argc, char **argv) {
  if (argc < 8) {
    fprintf(stderr, "usage: fmu_driver BINARY RESOURCE_URI GUID me|cs STEP STEPS VR...\n");
    return 2;
  }
  int cs = strcmp(argv[4], "cs") == 0;
  double h = atof(argv[5]);
  int steps = atoi(argv[6]);
  size_t n = (size_t)(argc - 7);
  fmi2ValueReference *vr = malloc(n * sizeof *vr);
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *k[4], *stage = malloc(n * sizeof *stage);
  for (int s = 0; s < 4; ++s) k[s] = malloc(n * sizeof *k[s]);
  for (size_t i = 0; i < n; ++i) vr[i] = (fmi2ValueReference)strtoul(argv[7 + i], NULL, 10);
  if (!(library = load(argv[1]))) {
    fprintf(stderr, "cannot load %s\n", argv[1]);
    return 3;
  }
  fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
  fmi2Component c = FMI(fmi2Instantiate)("driver", cs ? fmi2CoSimulation : fmi2ModelExchange, argv[3], argv[2],
                                         &callbacks, fmi2False, fmi2False);
  if (!c) {
    fprintf(stderr, "fmi2Instantiate failed\n");
    return 4;
  }
  CHECK(FMI(fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
  CHECK(FMI(fmi2EnterInitializationMode)(c));
  CHECK(FMI(fmi2ExitInitializationMode)(c));
  double t = 0.0;
  if (!cs) {
    fmi2EventInfo info = {fmi2True, fmi2False, fmi2False, fmi2False, fmi2False, 0.0};
    while (info.newDiscreteStatesNeeded) CHECK(FMI(fmi2NewDiscreteStates)(c, &info));
    CHECK(FMI(fmi2EnterContinuousTimeMode)(c));
    CHECK(FMI(fmi2GetContinuousStates)(c, x, n));
  }
  for (int step = 0; step < steps; ++step) {
    if (cs) {
      CHECK(FMI(fmi2DoStep)(c, t, h, fmi2True));
      t = (step + 1) * h;
    } else {  /* classical Runge-Kutta: k1..k4 at t, t + h/2, t + h/2, t + h */
      static const double at[4] = {0.0, 0.5, 0.5, 1.0};
      for (int s = 0; s < 4; ++s) {
        for (size_t i = 0; i < n; ++i) stage[i] = s ? x[i] + at[s] * h * k[s - 1][i] : x[i];
        CHECK(FMI(fmi2SetTime)(c, t + at[s] * h));
        CHECK(FMI(fmi2SetContinuousStates)(c, stage, n));
        CHECK(FMI(fmi2GetDerivatives)(c, k[s], n));
      }
      for (size_t i = 0; i < n; ++i) x[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
      t = (step + 1) * h;
      CHECK(FMI(fmi2SetTime)(c, t));
      CHECK(FMI(fmi2SetContinuousStates)(c, x, n));
      fmi2Boolean enterEventMode, terminate;
      CHECK(FMI(fmi2CompletedIntegratorStep)(c, fmi2True, &enterEventMode, &terminate));
    }
    CHECK(FMI(fmi2GetReal)(c, vr, n, y));
    printf("%.17g", t);
    for (size_t i = 0; i < n; ++i) printf(" %.17g", y[i]);
    printf("\n");
  }
  FMI(fmi2Terminate)(c);
  FMI(fmi2FreeInstance)(c);
  return 0;
}
