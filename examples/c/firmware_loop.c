/* A 1 kHz firmware loop skeleton around Panda's f32 controller (examples/c, docs/c.md).
 *
 * The library is the generated crate's static library built without std:
 *     cargo build --release --no-default-features --features panic-handler   (panic = "abort")
 * The loop uses nothing of libc but <math.h>: the controller lives in static storage (no
 * malloc), and the sensor, the actuators and the timer are the board's (fakes here).
 *
 * On the host, the fake sensor replays the 40 ticks `tvsmc serve` recorded for the crate
 * (tests/c/ticks.h, 1 ms apart), and the fake actuator compares each τ with the recorded one:
 * the program exits 0 when every tick is ok and agrees to the f32 self-check's tolerance. On a
 * board, read the encoders in sensor_read, write the drives in actuator_write, wait for the
 * timer's interrupt in wait_for_tick, and run forever. C11 (for _Alignas).
 *
 * `make thumbv7em` builds the same loop for a Cortex-M4F and runs it under QEMU (docs/c.md,
 * "Cortex-M4"); after_init() is its harness's stack measurement there, a no-op otherwise.
 */
#include "tvsmc_panda_controller.h"
#include "ticks.h"

#include <math.h>

#ifdef FIRMWARE_LOOP_HOOKS /* a target's test harness, e.g. thumbv7em/stack.h (docs/c.md) */
#include FIRMWARE_LOOP_HOOKS
#else
#define after_init() ((void)0)
#endif

#define N TVSMC_PANDA_N

/* The controller's memory: static, aligned, sized by the header's bound. */
static _Alignas(TVSMC_PANDA_CONTROLLER_ALIGN) unsigned char controller[TVSMC_PANDA_CONTROLLER_SIZE];

/* --- The board (fakes) --------------------------------------------------------------------- */

static unsigned long tick_count; /* the timer's count of 1 ms periods */
static unsigned mismatches;

/* Positions (rad) and rates (rad/s) of the joints at the current tick; 0 when read. */
static int sensor_read(float q[N], float qd[N]) {
    const tvsmc_panda_tick *x = &TVSMC_PANDA_TICKS[tick_count % TVSMC_PANDA_TICK_COUNT];
    int i;
    for (i = 0; i < N; i++) {
        q[i] = x->q[i];
        qd[i] = x->qd[i];
    }
    return 0;
}

/* The torques (N m) to the drives. Here: checked against the recorded τ. */
static void actuator_write(const float tau[N]) {
    const tvsmc_panda_tick *x = &TVSMC_PANDA_TICKS[tick_count % TVSMC_PANDA_TICK_COUNT];
    double scale = 0.0;
    int i;
    for (i = 0; i < N; i++) scale = fmax(scale, fabs(x->tau[i]));
    for (i = 0; i < N; i++) {
        double bound = TVSMC_PANDA_TOL_TAU * fmax(fabs(x->tau[i]), TVSMC_PANDA_FLOOR * scale);
        if (!(fabs((double)tau[i] - x->tau[i]) <= bound)) mismatches++;
    }
}

/* Blocks until the next 1 ms period (a timer interrupt, WFI). */
static void wait_for_tick(void) { tick_count++; }

/* --- The loop --------------------------------------------------------------------------------- */

int main(void) {
    float q[N], qd[N], tau[N];
    int faults = 0;
    if (tvsmc_panda_controller_size() > sizeof controller ||
        tvsmc_panda_init(controller, sizeof controller, 0) != TVSMC_PANDA_OK)
        return 2; /* a library of another crate than the header's */
    after_init();
    /* On a board: for (;;). The host run stops after the recorded ticks. */
    while (tick_count < TVSMC_PANDA_TICK_COUNT) {
        double t = (double)tick_count * 1e-3; /* s since the start of the reference */
        int s;
        if (sensor_read(q, qd) != 0) {
            q[0] = NAN; /* a failed read: the controller faults, τ = 0 */
        }
        s = tvsmc_panda_step(controller, t, q, qd, tau, 0);
        if (s != TVSMC_PANDA_OK) faults++; /* τ = 0 (or held): latched until tvsmc_panda_reset */
        actuator_write(tau);
        wait_for_tick();
    }
    return faults != 0 || mismatches != 0;
}
