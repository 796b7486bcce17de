/* Memory-check driver of the two FMUs (run it under valgrind: tests/valgrind/run.sh).
 *
 *   driver cycles <plant dir> <controller dir> <cycles> <plant steps> <controller steps>
 *   driver reload <plant dir> <controller dir> <times>
 *
 * Each directory is an extracted FMU (modelDescription.xml, binaries/linux64/<id>.so).
 * `cycles`: both libraries are dlopen'ed once and stay loaded (memory a library keeps for the
 * whole process is then "still reachable", not a leak); each cycle instantiates both (and one refused instantiation),
 * sets up, initializes, runs <controller steps> of the closed loop on the circle task (the coupling
 * of bench/coupling.py), continues the plant alone up to <plant steps>, makes a series of refused calls
 * (each must return fmi2Error and log a message), takes both FMU states, serializes them, deserializes
 * them (fresh and into a reused state), restores and steps again, refuses corrupted bytes, frees
 * everything; every 10th cycle also resets and re-initializes. Every other cycle runs the controller
 * with threads = 2 (its worker thread started at initialization, joined at reset and free). Any
 * unexpected status exits 1.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer, fmi2Boolean, fmi2Status;
typedef const char *fmi2String;
typedef char fmi2Byte;
enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal };

typedef void (*Logger)(void *, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef struct {
    Logger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} Callbacks;

typedef struct {
    const char *dir;
    char guid[128], id[128];
    char *xml;
    void *dl;
    fmi2Component (*instantiate)(fmi2String, int, fmi2String, fmi2String, const Callbacks *, fmi2Boolean, fmi2Boolean);
    void (*free_instance)(fmi2Component);
    fmi2Status (*setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
    fmi2Status (*enter)(fmi2Component), (*exit_init)(fmi2Component), (*terminate)(fmi2Component), (*reset)(fmi2Component);
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
    fmi2Status (*set_integer)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Integer *);
    fmi2Status (*do_step)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
    fmi2Status (*get_state)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*set_state)(fmi2Component, fmi2FMUstate);
    fmi2Status (*free_state)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*state_size)(fmi2Component, fmi2FMUstate, size_t *);
    fmi2Status (*serialize)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
    fmi2Status (*deserialize)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);
} Fmu;

static long messages[5];  /* logged messages by status */
static char last_message[4096];

static void logger(void *env, fmi2String name, fmi2Status status, fmi2String category, fmi2String format, ...) {
    (void)env; (void)name; (void)category;
    va_list ap;
    va_start(ap, format);
    vsnprintf(last_message, sizeof last_message, format, ap);
    va_end(ap);
    if (status >= 0 && status < 5) messages[status]++;
}

static const Callbacks callbacks = {logger, NULL, NULL, NULL, NULL};

static void die(const char *what, const char *detail) {
    fprintf(stderr, "driver: FAILED: %s %s (last message: %s)\n", what, detail ? detail : "", last_message);
    exit(1);
}

#define OK(call) do { if ((call) != fmi2OK) die(#call, "did not return fmi2OK"); } while (0)
/* A refused call: fmi2Error and one more error message. */
#define REFUSED(call) do { long before_ = messages[fmi2Error]; \
    if ((call) != fmi2Error) die(#call, "did not return fmi2Error"); \
    if (messages[fmi2Error] != before_ + 1) die(#call, "logged no error message"); } while (0)

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) die("cannot open", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (!s || fread(s, 1, (size_t)n, f) != (size_t)n) die("cannot read", path);
    s[n] = 0;
    fclose(f);
    return s;
}

/* The value of attribute `attr` after position `from` in the model description. */
static void attribute(const char *from, const char *attr, char *out, size_t size) {
    char key[64];
    snprintf(key, sizeof key, "%s=\"", attr);
    const char *p = strstr(from, key);
    if (!p) die("attribute not found:", attr);
    p += strlen(key);
    const char *end = strchr(p, '"');
    if (!end || (size_t)(end - p) >= size) die("bad attribute", attr);
    memcpy(out, p, (size_t)(end - p));
    out[end - p] = 0;
}

static fmi2ValueReference vr(const Fmu *fmu, const char *name) {
    char key[128], value[32];
    snprintf(key, sizeof key, "name=\"%s\"", name);
    const char *p = strstr(fmu->xml, key);
    if (!p) die("no variable", name);
    attribute(p, "valueReference", value, sizeof value);
    return (fmi2ValueReference)strtoul(value, NULL, 10);
}

static void *symbol(Fmu *fmu, const char *name) {
    void *f = dlsym(fmu->dl, name);
    if (!f) die("missing symbol", name);
    return f;
}

static void load(Fmu *fmu, const char *dir) {
    char path[4096];
    fmu->dir = dir;
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    fmu->xml = read_file(path);
    attribute(fmu->xml, "guid", fmu->guid, sizeof fmu->guid);
    attribute(fmu->xml, "modelIdentifier", fmu->id, sizeof fmu->id);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, fmu->id);
    fmu->dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!fmu->dl) die("dlopen", dlerror());
    *(void **)&fmu->instantiate = symbol(fmu, "fmi2Instantiate");
    *(void **)&fmu->free_instance = symbol(fmu, "fmi2FreeInstance");
    *(void **)&fmu->setup = symbol(fmu, "fmi2SetupExperiment");
    *(void **)&fmu->enter = symbol(fmu, "fmi2EnterInitializationMode");
    *(void **)&fmu->exit_init = symbol(fmu, "fmi2ExitInitializationMode");
    *(void **)&fmu->terminate = symbol(fmu, "fmi2Terminate");
    *(void **)&fmu->reset = symbol(fmu, "fmi2Reset");
    *(void **)&fmu->get_real = symbol(fmu, "fmi2GetReal");
    *(void **)&fmu->set_real = symbol(fmu, "fmi2SetReal");
    *(void **)&fmu->set_integer = symbol(fmu, "fmi2SetInteger");
    *(void **)&fmu->do_step = symbol(fmu, "fmi2DoStep");
    *(void **)&fmu->get_state = symbol(fmu, "fmi2GetFMUstate");
    *(void **)&fmu->set_state = symbol(fmu, "fmi2SetFMUstate");
    *(void **)&fmu->free_state = symbol(fmu, "fmi2FreeFMUstate");
    *(void **)&fmu->state_size = symbol(fmu, "fmi2SerializedFMUstateSize");
    *(void **)&fmu->serialize = symbol(fmu, "fmi2SerializeFMUstate");
    *(void **)&fmu->deserialize = symbol(fmu, "fmi2DeSerializeFMUstate");
}

static void unload(Fmu *fmu) {
    free(fmu->xml);
    if (dlclose(fmu->dl)) die("dlclose", fmu->id);
}

/* The coupling: controller inputs from plant outputs of the same name, plant torques from the
 * controller, and the reference x_d, xd_dot, xd_ddot of the circle task (bench/scenarios.py). */
enum { N_ARM = 12, N_REF = 9, N_TAU = 6 };
typedef struct {
    fmi2ValueReference plant_arm[N_ARM], ctrl_in[N_ARM + N_REF], ctrl_tau[N_TAU], plant_tau[N_TAU];
    fmi2Real in[N_ARM + N_REF], tau[N_TAU];
} Coupling;

static void couple(Coupling *k, const Fmu *plant, const Fmu *ctrl) {
    const char *arm[N_ARM] = {"left.q[1]", "left.q[2]", "left.q[3]", "left.qd[1]", "left.qd[2]", "left.qd[3]",
                              "right.q[1]", "right.q[2]", "right.q[3]", "right.qd[1]", "right.qd[2]", "right.qd[3]"};
    const char *ref[N_REF] = {"xd[1]", "xd[2]", "xd[3]", "xd_dot[1]", "xd_dot[2]", "xd_dot[3]",
                              "xd_ddot[1]", "xd_ddot[2]", "xd_ddot[3]"};
    const char *tau[N_TAU] = {"left.tau[1]", "left.tau[2]", "left.tau[3]", "right.tau[1]", "right.tau[2]", "right.tau[3]"};
    for (int i = 0; i < N_ARM; i++) k->plant_arm[i] = vr(plant, arm[i]), k->ctrl_in[i] = vr(ctrl, arm[i]);
    for (int i = 0; i < N_REF; i++) k->ctrl_in[N_ARM + i] = vr(ctrl, ref[i]);
    for (int i = 0; i < N_TAU; i++) k->ctrl_tau[i] = vr(ctrl, tau[i]), k->plant_tau[i] = vr(plant, tau[i]);
}

static void feed_controller(Coupling *k, const Fmu *plant, fmi2Component p, const Fmu *ctrl, fmi2Component c, double t) {
    const double w = 2 * 3.14159265358979323846 / 5.0, s = sin(w * t), co = cos(w * t);
    const double ref[N_REF] = {0.65 + 0.1 * s, 0.12 * co, 0, 0.1 * w * co, -0.12 * w * s, 0,
                               -0.1 * w * w * s, -0.12 * w * w * co, 0};
    OK(plant->get_real(p, k->plant_arm, N_ARM, k->in));
    memcpy(k->in + N_ARM, ref, sizeof ref);
    OK(ctrl->set_real(c, k->ctrl_in, N_ARM + N_REF, k->in));
}

static void initialize(Coupling *k, const Fmu *plant, fmi2Component p, const Fmu *ctrl, fmi2Component c) {
    OK(plant->setup(p, 0, 0, 0, 0, 0));
    OK(ctrl->setup(c, 0, 0, 0, 0, 0));
    OK(plant->enter(p));
    OK(ctrl->enter(c));
    OK(plant->exit_init(p));
    feed_controller(k, plant, p, ctrl, c, 0);
    OK(ctrl->exit_init(c));
}

/* Closed loop from step `from` to `to` (1 ms steps). */
static void closed_loop(Coupling *k, const Fmu *plant, fmi2Component p, const Fmu *ctrl, fmi2Component c, int from, int to) {
    const double h = 1e-3;
    for (int i = from; i < to; i++) {
        if (i) feed_controller(k, plant, p, ctrl, c, i * h);
        OK(ctrl->do_step(c, i * h, h, 1));
        OK(ctrl->get_real(c, k->ctrl_tau, N_TAU, k->tau));
        OK(plant->set_real(p, k->plant_tau, N_TAU, k->tau));
        OK(plant->do_step(p, i * h, h, 1));
    }
}

static void refused_calls(const Fmu *fmu, fmi2Component c, double t, fmi2ValueReference input, fmi2ValueReference parameter) {
    const fmi2Real nan = NAN, one = 1.0;
    fmi2Real out[2];
    const fmi2ValueReference unknown[2] = {input, 100000};
    REFUSED(fmu->set_real(c, &input, 1, &nan));
    REFUSED(fmu->set_real(c, &parameter, 1, &one));  /* a parameter after initialization */
    REFUSED(fmu->get_real(c, unknown, 2, out));
    REFUSED(fmu->get_real(c, &input, 100000, out));  /* nvr beyond the variables: checked before use */
    REFUSED(fmu->get_real(c, NULL, 1, out));
    REFUSED(fmu->do_step(c, t, -1e-3, 1));
    REFUSED(fmu->do_step(c, t + 1.0, 1e-3, 1));
    REFUSED(fmu->enter(c));
    REFUSED(fmu->set_state(c, NULL));
}

/* Get, serialize, deserialize (fresh and reused), restore, refuse corrupt bytes, free. */
static void states(const Fmu *fmu, fmi2Component c, double t) {
    fmi2FMUstate saved = NULL, copy = NULL;
    size_t n = 0;
    OK(fmu->get_state(c, &saved));
    OK(fmu->get_state(c, &saved));  /* reuses the snapshot */
    OK(fmu->state_size(c, saved, &n));
    fmi2Byte *bytes = malloc(n);
    if (!bytes) die("malloc", NULL);
    OK(fmu->serialize(c, saved, bytes, n));
    OK(fmu->deserialize(c, bytes, n, &copy));
    OK(fmu->deserialize(c, bytes, n, &copy));  /* into the existing state */
    OK(fmu->do_step(c, t, 1e-3, 1));
    OK(fmu->set_state(c, copy));
    OK(fmu->do_step(c, t, 1e-3, 1));
    OK(fmu->set_state(c, saved));
    REFUSED(fmu->deserialize(c, bytes, n / 2, &copy));
    bytes[n / 2] ^= 1;
    REFUSED(fmu->deserialize(c, bytes, n, &copy));
    REFUSED(fmu->serialize(c, saved, bytes, n - 1));
    OK(fmu->set_state(c, copy));  /* untouched by the refused calls */
    OK(fmu->free_state(c, &saved));
    OK(fmu->free_state(c, &copy));
    if (saved || copy) die("fmi2FreeFMUstate", "did not null the state");
    free(bytes);
}

static int reload(const char *plant_dir, const char *ctrl_dir, int times) {
    for (int i = 0; i < times; i++) {
        Fmu plant = {0}, ctrl = {0};
        Coupling k;
        load(&plant, plant_dir);
        load(&ctrl, ctrl_dir);
        couple(&k, &plant, &ctrl);
        fmi2Component p = plant.instantiate("plant", 1, plant.guid, "", &callbacks, 0, 0);
        fmi2Component c = ctrl.instantiate("controller", 1, ctrl.guid, "", &callbacks, 0, 0);
        if (!p || !c) die("fmi2Instantiate", "returned NULL");
        initialize(&k, &plant, p, &ctrl, c);
        closed_loop(&k, &plant, p, &ctrl, c, 0, 5);
        plant.free_instance(p);
        ctrl.free_instance(c);
        unload(&plant);
        unload(&ctrl);
    }
    printf("driver: %d loads and unloads of both libraries: OK\n", times);
    return 0;
}

int main(int argc, char **argv) {
    if (argc == 5 && !strcmp(argv[1], "reload")) return reload(argv[2], argv[3], atoi(argv[4]));
    if (argc != 7 || strcmp(argv[1], "cycles")) {
        fprintf(stderr, "usage: %s cycles <plant dir> <controller dir> <cycles> <plant steps> <controller steps>\n"
                        "       %s reload <plant dir> <controller dir> <times>\n", argv[0], argv[0]);
        return 2;
    }
    argv++;
    Fmu plant = {0}, ctrl = {0};
    load(&plant, argv[1]);
    load(&ctrl, argv[2]);
    const int cycles = atoi(argv[3]), plant_steps = atoi(argv[4]), ctrl_steps = atoi(argv[5]);
    if (cycles < 1 || ctrl_steps < 1 || plant_steps < ctrl_steps) die("bad arguments", NULL);
    Coupling k;
    couple(&k, &plant, &ctrl);
    const fmi2ValueReference k_lin = vr(&plant, "grasp.k_lin"), k1 = vr(&ctrl, "K1[1]"), threads = vr(&ctrl, "threads");
    const fmi2Integer two = 2;
    long expected_errors = 0;
    for (int cycle = 0; cycle < cycles; cycle++) {
        long before = messages[fmi2Error];
        if (plant.instantiate("refused", 1, "{not-this-guid}", "", &callbacks, 0, 0)) die("wrong GUID", "accepted");
        if (messages[fmi2Error] != before + 1) die("refused fmi2Instantiate", "logged nothing");
        fmi2Component p = plant.instantiate("plant", 1, plant.guid, "", &callbacks, 0, 0);
        fmi2Component c = ctrl.instantiate("controller", 1, ctrl.guid, "", &callbacks, 0, 0);
        if (!p || !c) die("fmi2Instantiate", "returned NULL");
        if (cycle % 2 == 0) OK(ctrl.set_integer(c, &threads, 1, &two));
        initialize(&k, &plant, p, &ctrl, c);
        closed_loop(&k, &plant, p, &ctrl, c, 0, ctrl_steps);
        for (int i = ctrl_steps; i < plant_steps; i++) OK(plant.do_step(p, i * 1e-3, 1e-3, 1));
        refused_calls(&plant, p, plant_steps * 1e-3, k.plant_tau[0], k_lin);
        refused_calls(&ctrl, c, ctrl_steps * 1e-3, k.ctrl_in[N_ARM], k1);
        states(&plant, p, plant_steps * 1e-3);
        states(&ctrl, c, ctrl_steps * 1e-3);
        expected_errors += 1 + 2 * (9 + 3);
        if (cycle % 10 == 0) {  /* reset both and run again briefly */
            OK(plant.reset(p));
            OK(ctrl.reset(c));
            initialize(&k, &plant, p, &ctrl, c);
            closed_loop(&k, &plant, p, &ctrl, c, 0, 5);
        }
        OK(plant.terminate(p));
        if (cycle % 2) OK(ctrl.terminate(c));  /* free from stepComplete and from terminated */
        plant.free_instance(p);
        ctrl.free_instance(c);
    }
    if (messages[fmi2Error] != expected_errors || messages[fmi2Fatal] || messages[fmi2Warning])
        die("unexpected message count", NULL);
    printf("driver: %d cycles of %s (%d steps) and %s (%d steps): OK, %ld refused calls logged\n", cycles,
           plant.id, plant_steps, ctrl.id, ctrl_steps, messages[fmi2Error]);
    free(plant.xml);  /* the libraries stay loaded (see the top) */
    free(ctrl.xml);
    return 0;
}
