/* Time per tvsmc_panda_step over 10^6 calls on a pinned thread (examples/c, docs/c.md).
 *
 * The controller replays the 40 ticks `tvsmc serve` recorded (tests/c/ticks.h of the crate),
 * reset untimed after each 40, so every timed call is an ok tick of the real law (a faulted
 * step would be a shorter path: the program fails if one is not ok). Each call is timed alone
 * with clock_gettime(CLOCK_MONOTONIC) (vDSO: no system call); the timer's own cost, measured the
 * same way around nothing, is printed and not subtracted. Prints key=value lines:
 * p50, p99, p99.9, max (ns), max/p50, and how many calls took over 3 p50. Build with
 * -DREAL=float for an f32 crate.
 *
 * Quiet blocks: the calls are also timed in blocks of QUIET_BLOCK; between blocks (untimed) the
 * program reads the pinned CPU's interrupt count (/proc/interrupts, every line's column of that
 * CPU: the timer, IPIs, devices) and the thread's context switches (getrusage RUSAGE_THREAD,
 * voluntary and involuntary) and both the wall clock and the thread's CPU time
 * (CLOCK_THREAD_CPUTIME_ID). With CONFIG_PARAVIRT_TIME_ACCOUNTING (KVM's steal time) a task's
 * CPU time leaves out the time the host took the vCPU away, so wall minus CPU time over a block
 * is that steal (and any preemption). A block with no interrupt, no context switch and less
 * than QUIET_STEAL_NS of steal ran on a quiet CPU; `quiet_*` are the quantiles over the calls
 * of those blocks only. `steal_ns` is the total over all blocks; `*_blocks` count the blocks
 * each test excluded (a block can fail several).
 *
 * The control: built with -DCANARY (bench_canary), the timed call is a fixed chain of CANARY_OPS
 * dependent multiply-adds on registers instead of the step (no memory, no branch but the
 * loop's, the same work every call). Whatever spread it shows is the machine's.
 *     bench_step [calls] [cpu] [fifo]   (default 1000000, the last CPU; fifo: SCHED_FIFO 50,
 *                                        as a real-time loop runs, if allowed)
 */
#define _GNU_SOURCE
#include "tvsmc_panda_controller.h"
#include "ticks.h"

#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#ifndef REAL
#define REAL double
#endif
#ifndef LABEL
#define LABEL "f64"
#endif

static _Alignas(TVSMC_PANDA_CONTROLLER_ALIGN) unsigned char mem[TVSMC_PANDA_CONTROLLER_SIZE];

static long long now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static int by_value(const void *a, const void *b) {
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}

/* Calls per quiet block: ~0.3 ms, well under the guest's timer period. */
#define QUIET_BLOCK 100
/* Wall minus CPU time that still counts as quiet: the clocks' own reading error. */
#define QUIET_STEAL_NS 2000

#ifdef CANARY
#define CANARY_OPS 2500
/* The control's work: CANARY_OPS dependent multiply-adds. */
static double canary(double x) {
    int i;
    for (i = 0; i < CANARY_OPS; i++) x = x * 0.9999999 + 1e-9;
    return x;
}
#endif

static long long clock_ns(clockid_t id) {
    struct timespec ts;
    clock_gettime(id, &ts);
    return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* The interrupts /proc/interrupts counts on `cpu` (the sum of its column), or -1. */
static long long interrupts_on(int cpu) {
    char line[4096];
    long long total = 0;
    FILE *f = fopen("/proc/interrupts", "r");
    if (!f) return -1;
    if (!fgets(line, sizeof line, f)) { /* the header: CPU0 CPU1 ... */
        fclose(f);
        return -1;
    }
    while (fgets(line, sizeof line, f)) {
        char *p = strchr(line, ':'), *end;
        int c;
        if (!p) continue;
        p++;
        for (c = 0; c <= cpu; c++) {
            long long v = strtoll(p, &end, 10);
            if (end == p) break; /* a line with fewer columns (ERR, MIS) */
            if (c == cpu) total += v;
            p = end;
        }
    }
    fclose(f);
    return total;
}

/* The thread's context switches, voluntary and involuntary. */
static long switches(void) {
    struct rusage r;
    if (getrusage(RUSAGE_THREAD, &r) != 0) return -1;
    return r.ru_nvcsw + r.ru_nivcsw;
}

/* The q-quantile of the sorted v (nearest rank). */
static long long quantile(const long long *v, long n, double q) {
    long k = (long)(q * (double)n);
    return v[k < n ? k : n - 1];
}

int main(int argc, char **argv) {
    long calls = argc > 1 ? atol(argv[1]) : 1000000L;
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    int cpu = argc > 2 ? atoi(argv[2]) : (int)(cpus - 1);
    long long *ns = malloc((size_t)calls * sizeof *ns), overhead[1000], irq0 = 0;
    long long *quiet = malloc((size_t)calls * sizeof *quiet);
    long nquiet = 0, blocks = 0, quiet_blocks = 0, sw0 = 0;
    long irq_blocks = 0, switch_blocks = 0, steal_blocks = 0;
    long long wall0 = 0, cpu0 = 0, steal = 0;
    REAL tau[TVSMC_PANDA_N], sigma[TVSMC_PANDA_N];
    volatile REAL sink = 0;
    cpu_set_t set;
    long k, bad = 0;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
        perror("sched_setaffinity");
        return 1;
    }
    if (argc > 3) {
        struct sched_param sp;
        sp.sched_priority = 50;
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
            perror("sched_setscheduler");
            return 1;
        }
    }
    if (!ns || !quiet || tvsmc_panda_init(mem, sizeof mem, NULL) != TVSMC_PANDA_OK) return 1;
    if (interrupts_on(cpu) < 0 || switches() < 0) {
        fprintf(stderr, "cannot read /proc/interrupts or getrusage\n");
        return 1;
    }
    for (k = 0; k < 1000; k++) {
        long long t0 = now_ns();
        overhead[k] = now_ns() - t0;
    }
    qsort(overhead, 1000, sizeof *overhead, by_value);
    /* Warm-up: 10^4 calls untimed. */
    for (k = -10000; k < calls; k++) {
        const tvsmc_panda_tick *x = &TVSMC_PANDA_TICKS[(k + 10000) % TVSMC_PANDA_TICK_COUNT];
        const REAL *qd = x->has_qd ? x->qd : NULL;
        long long t0, t1;
        int s;
        if (x == &TVSMC_PANDA_TICKS[0]) tvsmc_panda_reset(mem, NULL);
        if (k >= 0 && k % QUIET_BLOCK == 0) {
            irq0 = interrupts_on(cpu);
            sw0 = switches();
            cpu0 = clock_ns(CLOCK_THREAD_CPUTIME_ID);
            wall0 = now_ns();
        }
        t0 = now_ns();
#ifdef CANARY
        tau[0] = (REAL)canary((double)x->t);
        s = TVSMC_PANDA_OK;
        (void)qd;
        (void)sigma;
#else
        s = tvsmc_panda_step(mem, x->t, x->q, qd, tau, sigma);
#endif
        t1 = now_ns();
        sink += tau[0];
        if (s != TVSMC_PANDA_OK) bad++;
        if (k >= 0) ns[k] = t1 - t0;
        if (k >= 0 && (k % QUIET_BLOCK == QUIET_BLOCK - 1 || k == calls - 1)) {
            long long wall = now_ns() - wall0, used = clock_ns(CLOCK_THREAD_CPUTIME_ID) - cpu0;
            int irq = interrupts_on(cpu) != irq0, sw = switches() != sw0;
            int stolen = wall - used > QUIET_STEAL_NS;
            blocks++;
            steal += wall - used;
            irq_blocks += irq;
            switch_blocks += sw;
            steal_blocks += stolen;
            if (!irq && !sw && !stolen) {
                long j;
                quiet_blocks++;
                for (j = k - k % QUIET_BLOCK; j <= k; j++) quiet[nquiet++] = ns[j];
            }
        }
    }
    if (bad) {
        fprintf(stderr, "%ld ticks not ok\n", bad);
        return 1;
    }
    qsort(ns, (size_t)calls, sizeof *ns, by_value);
    {
        long long p50 = quantile(ns, calls, 0.5), max = ns[calls - 1];
        long over = 0;
        for (k = 0; k < calls; k++) over += ns[k] > 3 * p50;
        printf("c_step_" LABEL "_calls=%ld\nc_step_" LABEL "_cpu=%d\n", calls, cpu);
        printf("c_step_" LABEL "_p50_ns=%lld\nc_step_" LABEL "_p99_ns=%lld\n", p50, quantile(ns, calls, 0.99));
        printf("c_step_" LABEL "_p999_ns=%lld\nc_step_" LABEL "_max_ns=%lld\n", quantile(ns, calls, 0.999), max);
        printf("c_step_" LABEL "_max_over_p50=%.2f\n", (double)max / (double)p50);
        printf("c_step_" LABEL "_over_3p50=%ld\n", over);
        printf("c_step_" LABEL "_sched=%s\n", argc > 3 ? "fifo" : "other");
        printf("c_step_" LABEL "_timer_p50_ns=%lld\n", quantile(overhead, 1000, 0.5));
        printf("c_step_" LABEL "_quiet_blocks=%ld\nc_step_" LABEL "_blocks=%ld\n", quiet_blocks, blocks);
        printf("c_step_" LABEL "_irq_blocks=%ld\nc_step_" LABEL "_switch_blocks=%ld\n", irq_blocks,
               switch_blocks);
        printf("c_step_" LABEL "_steal_blocks=%ld\nc_step_" LABEL "_steal_ns=%lld\n", steal_blocks, steal);
    }
    if (nquiet > 0) {
        long long p50, max;
        qsort(quiet, (size_t)nquiet, sizeof *quiet, by_value);
        p50 = quantile(quiet, nquiet, 0.5);
        max = quiet[nquiet - 1];
        printf("c_step_" LABEL "_quiet_p50_ns=%lld\nc_step_" LABEL "_quiet_p999_ns=%lld\n", p50,
               quantile(quiet, nquiet, 0.999));
        printf("c_step_" LABEL "_quiet_max_ns=%lld\nc_step_" LABEL "_quiet_max_over_p50=%.2f\n", max,
               (double)max / (double)p50);
        {
            long over = 0, j;
            for (j = 0; j < nquiet; j++) over += quiet[j] > 3 * p50;
            printf("c_step_" LABEL "_quiet_over_3p50=%ld\n", over);
        }
    }
    free(quiet);
    free(ns);
    return 0;
}
