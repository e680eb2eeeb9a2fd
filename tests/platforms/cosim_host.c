/* A fixed-step FMI 2.0 Co-Simulation host in one C file, compiled for every platform that can run
 * here (gcc for linux64, mingw for win64 under Wine, an aarch64 cross compiler for qemu-user), so
 * the same host drives each platform's binary of an FMU and the runs can be compared bit for bit.
 *
 * Usage: cosim_host SPEC OUT.csv
 * SPEC is a text file, one directive a line (written by tests/platforms/closed_loop.py):
 *   step H N                        communication step h (s, as %a or decimal) and step count N
 *   fmu NAME LIBRARY GUID URI       an FMU instance: its binary, GUID and fmuResourceLocation
 *   real NAME VR VALUE              a Real start value (set in Instantiated)
 *   bool NAME VR 0|1                a Boolean start value
 *   conn FROM VR TO VR              a Real connection, applied in file order at every t_k
 *   out NAME VR COLUMN              a recorded Real output
 *   clock sum                       t_k+1 = t_k + h (OMSimulator's clock) instead of t_k = k*h
 * At each t_k = k*h (k = 0..N): every connection in order (for controller + plant: the plant's
 * q, qd to the controller, then the controller's tau to the plant: the project master's
 * dependency order), one CSV row, then fmi2DoStep(t_k, h) on every FMU in file order. The CSV holds
 * t and each output as the 16 hex digits of its IEEE-754 bits, so a comparison is exact.
 * Every non-OK status is printed with the FMU's log and makes the exit status 1. */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _WIN32
#include <windows.h>
typedef HMODULE lib_t;
static lib_t lib_open(const char *path) { return LoadLibraryA(path); }
static void *lib_sym(lib_t l, const char *name) { return (void *)GetProcAddress(l, name); }
static unsigned long lib_error(void) { return GetLastError(); }
#else
#include <dlfcn.h>
typedef void *lib_t;
static lib_t lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *lib_sym(lib_t l, const char *name) { return dlsym(l, name); }
static unsigned long lib_error(void) { return 0; }
#endif

/* The FMI 2.0 types this host needs (fmi2TypesPlatform.h, fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef int fmi2Status; /* 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal, 5 Pending */
typedef struct {
    void (*logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;
typedef fmi2Component (*instantiate_t)(const char *, int, const char *, const char *,
                                       const fmi2CallbackFunctions *, int, int);
typedef fmi2Status (*setup_t)(fmi2Component, int, double, double, int, double);
typedef fmi2Status (*comp_t)(fmi2Component);
typedef fmi2Status (*real_t)(fmi2Component, const unsigned *, size_t, double *);
typedef fmi2Status (*setreal_t)(fmi2Component, const unsigned *, size_t, const double *);
typedef fmi2Status (*setbool_t)(fmi2Component, const unsigned *, size_t, const int *);
typedef fmi2Status (*dostep_t)(fmi2Component, double, double, int);
typedef void (*free_t)(fmi2Component);

#define MAX_FMUS 4
#define MAX_ITEMS 256
#define FIELD 1024

typedef struct {
    char name[FIELD];
    fmi2Component c;
    setreal_t set_real;
    real_t get_real;
    setbool_t set_bool;
    setup_t setup;
    comp_t enter_init, exit_init;
    dostep_t do_step;
    comp_t terminate;
    free_t free_instance;
} fmu_t;

static fmu_t fmus[MAX_FMUS];
static int n_fmus;
static int failed;

static void logger(void *env, const char *instance, fmi2Status status, const char *category,
                   const char *message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %d %s] ", instance ? instance : "?", status, category ? category : "");
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static void check(fmi2Status s, const char *what, const char *fmu) {
    if (s != 0) {
        fprintf(stderr, "cosim_host: %s of %s returned status %d\n", what, fmu, s);
        failed = 1;
        if (s > 1) exit(1);
    }
}

static fmu_t *find(const char *name) {
    for (int i = 0; i < n_fmus; i++)
        if (strcmp(fmus[i].name, name) == 0) return &fmus[i];
    fprintf(stderr, "cosim_host: unknown FMU `%s` in the spec\n", name);
    exit(2);
}

static void *sym(lib_t l, const char *name, const char *lib) {
    void *p = lib_sym(l, name);
    if (!p) {
        fprintf(stderr, "cosim_host: %s has no symbol %s\n", lib, name);
        exit(2);
    }
    return p;
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

typedef struct {
    fmu_t *from, *to;
    unsigned from_vr, to_vr;
} conn_t;

static void exchange(const conn_t *conns, int n) {
    for (int j = 0; j < n; j++) {
        double v;
        check(conns[j].from->get_real(conns[j].from->c, &conns[j].from_vr, 1, &v), "fmi2GetReal",
              conns[j].from->name);
        check(conns[j].to->set_real(conns[j].to->c, &conns[j].to_vr, 1, &v), "fmi2SetReal",
              conns[j].to->name);
    }
}

static char *hexbits(double v, char *buf) {
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    snprintf(buf, 17, "%016llx", (unsigned long long)bits);
    return buf;
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: cosim_host SPEC OUT.csv\n");
        return 2;
    }
    FILE *spec = fopen(argv[1], "r");
    if (!spec) {
        fprintf(stderr, "cosim_host: cannot open the spec %s\n", argv[1]);
        return 2;
    }
    double h = 0;
    long long n_steps = -1;
    conn_t conns[MAX_ITEMS];
    int n_conns = 0;
    fmu_t *out_fmu[MAX_ITEMS];
    unsigned out_vr[MAX_ITEMS];
    char out_col[MAX_ITEMS][FIELD];
    int n_out = 0;
    int clock_sum = 0;
    char line[4 * FIELD], a[FIELD], b[FIELD], c[FIELD], d[FIELD], e[FIELD];
    while (fgets(line, sizeof line, spec)) {
        if (sscanf(line, "%1023s", a) != 1 || a[0] == '#') continue;
        if (strcmp(a, "clock") == 0 && sscanf(line, "%*s %1023s", b) == 1 && strcmp(b, "sum") == 0) {
            clock_sum = 1;
        } else if (strcmp(a, "step") == 0 && sscanf(line, "%*s %1023s %lld", b, &n_steps) == 2) {
            h = strtod(b, NULL);
        } else if (strcmp(a, "fmu") == 0 &&
                   sscanf(line, "%*s %1023s %1023s %1023s %1023s", b, c, d, e) == 4) {
            if (n_fmus == MAX_FMUS) return 2;
            fmu_t *f = &fmus[n_fmus++];
            snprintf(f->name, FIELD, "%s", b);
            lib_t l = lib_open(c);
            if (!l) {
                fprintf(stderr, "cosim_host: cannot load %s (error %lu)\n", c, lib_error());
                return 1;
            }
            instantiate_t inst = (instantiate_t)sym(l, "fmi2Instantiate", c);
            f->set_real = (setreal_t)sym(l, "fmi2SetReal", c);
            f->get_real = (real_t)sym(l, "fmi2GetReal", c);
            f->set_bool = (setbool_t)sym(l, "fmi2SetBoolean", c);
            f->setup = (setup_t)sym(l, "fmi2SetupExperiment", c);
            f->enter_init = (comp_t)sym(l, "fmi2EnterInitializationMode", c);
            f->exit_init = (comp_t)sym(l, "fmi2ExitInitializationMode", c);
            f->do_step = (dostep_t)sym(l, "fmi2DoStep", c);
            f->terminate = (comp_t)sym(l, "fmi2Terminate", c);
            f->free_instance = (free_t)sym(l, "fmi2FreeInstance", c);
            f->c = inst(b, 1 /* fmi2CoSimulation */, d, e, &callbacks, 0, 0);
            if (!f->c) {
                fprintf(stderr, "cosim_host: fmi2Instantiate of %s returned NULL\n", b);
                return 1;
            }
        } else if (strcmp(a, "real") == 0 && sscanf(line, "%*s %1023s %1023s %1023s", b, c, d) == 3) {
            fmu_t *f = find(b);
            unsigned vr = (unsigned)strtoul(c, NULL, 10);
            double v = strtod(d, NULL);
            check(f->set_real(f->c, &vr, 1, &v), "fmi2SetReal (start value)", b);
        } else if (strcmp(a, "bool") == 0 && sscanf(line, "%*s %1023s %1023s %1023s", b, c, d) == 3) {
            fmu_t *f = find(b);
            unsigned vr = (unsigned)strtoul(c, NULL, 10);
            int v = atoi(d);
            check(f->set_bool(f->c, &vr, 1, &v), "fmi2SetBoolean (start value)", b);
        } else if (strcmp(a, "conn") == 0 &&
                   sscanf(line, "%*s %1023s %1023s %1023s %1023s", b, c, d, e) == 4) {
            if (n_conns == MAX_ITEMS) return 2;
            conns[n_conns].from = find(b);
            conns[n_conns].from_vr = (unsigned)strtoul(c, NULL, 10);
            conns[n_conns].to = find(d);
            conns[n_conns].to_vr = (unsigned)strtoul(e, NULL, 10);
            n_conns++;
        } else if (strcmp(a, "out") == 0 && sscanf(line, "%*s %1023s %1023s %1023s", b, c, d) == 3) {
            if (n_out == MAX_ITEMS) return 2;
            out_fmu[n_out] = find(b);
            out_vr[n_out] = (unsigned)strtoul(c, NULL, 10);
            snprintf(out_col[n_out], FIELD, "%s", d);
            n_out++;
        } else {
            fprintf(stderr, "cosim_host: cannot read the spec line: %s", line);
            return 2;
        }
    }
    fclose(spec);
    if (!(h > 0) || n_steps < 0 || n_fmus == 0) {
        fprintf(stderr, "cosim_host: the spec needs `step H N` (h > 0, N >= 0) and one `fmu`\n");
        return 2;
    }
    /* Initialization as the project's master: setup experiment, enter initialization mode, one
     * exchange of every connection, exit initialization mode. */
    double stop = (double)n_steps * h;
    for (int i = 0; i < n_fmus; i++) {
        check(fmus[i].setup(fmus[i].c, 0, 0.0, 0.0, 1, stop), "fmi2SetupExperiment", fmus[i].name);
        check(fmus[i].enter_init(fmus[i].c), "fmi2EnterInitializationMode", fmus[i].name);
    }
    exchange(conns, n_conns);
    for (int i = 0; i < n_fmus; i++)
        check(fmus[i].exit_init(fmus[i].c), "fmi2ExitInitializationMode", fmus[i].name);
    FILE *out = fopen(argv[2], "w");
    if (!out) {
        fprintf(stderr, "cosim_host: cannot write %s\n", argv[2]);
        return 2;
    }
    fprintf(out, "t");
    for (int j = 0; j < n_out; j++) fprintf(out, ",%s", out_col[j]);
    fputc('\n', out);
    char buf[17];
    double t_sum = 0.0;
    for (long long k = 0; k <= n_steps; k++) {
        /* The grid point, no running sum (as the project's master), or the running sum. */
        double t = clock_sum ? t_sum : (double)k * h;
        t_sum += h;
        exchange(conns, n_conns);
        fprintf(out, "%s", hexbits(t, buf));
        for (int j = 0; j < n_out; j++) {
            double v;
            check(out_fmu[j]->get_real(out_fmu[j]->c, &out_vr[j], 1, &v), "fmi2GetReal",
                  out_fmu[j]->name);
            fprintf(out, ",%s", hexbits(v, buf));
        }
        fputc('\n', out);
        if (k < n_steps)
            for (int i = 0; i < n_fmus; i++)
                check(fmus[i].do_step(fmus[i].c, t, h, 1), "fmi2DoStep", fmus[i].name);
    }
    for (int i = 0; i < n_fmus; i++) {
        check(fmus[i].terminate(fmus[i].c), "fmi2Terminate", fmus[i].name);
        fmus[i].free_instance(fmus[i].c);
    }
    if (fclose(out) != 0) {
        fprintf(stderr, "cosim_host: writing %s failed\n", argv[2]);
        return 1;
    }
    return failed;
}
