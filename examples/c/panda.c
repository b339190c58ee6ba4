/* Panda's controller from C (examples/c, docs/c.md): the 40 ticks `tvsmc serve` recorded for the
 * generated crate (its tests/c/ticks.h) through the C ABI and the static library. Exit 0 when
 * every τ and σ agrees to the self-check's tolerance. C11 (static storage with _Alignas).
 *     make -C examples/c    (or: cc -std=c11 -Ipanda/include -Ipanda/tests/c panda.c \
 *                            panda/target/release/libtvsmc_panda_controller.a -lm -lpthread -ldl)
 */
#include "tvsmc_panda_controller.h"
#include "ticks.h"

#include <math.h>
#include <stdio.h>

/* The controller in static storage: no allocation. */
static _Alignas(TVSMC_PANDA_CONTROLLER_ALIGN) unsigned char mem[TVSMC_PANDA_CONTROLLER_SIZE];

/* The largest error of got against e, in tolerances of max(|e_i|, FLOOR max_j |e_j|). */
static double error(const double *got, const double *e, double tol) {
    double scale = 0.0, worst = 0.0;
    int i;
    for (i = 0; i < TVSMC_PANDA_N; i++) scale = fmax(scale, fabs(e[i]));
    for (i = 0; i < TVSMC_PANDA_N; i++) {
        double r = fabs(got[i] - e[i]) / (tol * fmax(fabs(e[i]), TVSMC_PANDA_FLOOR * scale));
        if (!(r <= worst)) worst = r; /* a NaN is the worst */
    }
    return worst;
}

int main(void) {
    static const char *names[] = TVSMC_PANDA_JOINT_NAMES;
    double tau[TVSMC_PANDA_N], sigma[TVSMC_PANDA_N], worst = 0.0;
    tvsmc_panda_params p;
    int k, s;
    if (tvsmc_panda_controller_size() > sizeof mem) {
        fprintf(stderr, "the library is not the header's\n");
        return 1;
    }
    tvsmc_panda_default_params(&p); /* the config's values; change fields here */
    s = tvsmc_panda_init(mem, sizeof mem, &p);
    if (s != TVSMC_PANDA_OK) {
        fprintf(stderr, "init: %s\n", tvsmc_panda_strerror(s));
        return 1;
    }
    for (k = 0; k < TVSMC_PANDA_TICK_COUNT; k++) {
        const tvsmc_panda_tick *x = &TVSMC_PANDA_TICKS[k];
        double e;
        s = tvsmc_panda_step(mem, x->t, x->q, x->has_qd ? x->qd : NULL, tau, sigma);
        if (s != TVSMC_PANDA_OK) {
            fprintf(stderr, "t = %g s: %s\n", x->t, tvsmc_panda_strerror(s));
            return 1;
        }
        e = fmax(error(tau, x->tau, TVSMC_PANDA_TOL_TAU), error(sigma, x->sigma, TVSMC_PANDA_TOL_SIGMA));
        if (!(e <= worst)) worst = e;
    }
    printf("C: %d joints (%s … %s), %d ticks, worst error %.3g of the tolerance\n", TVSMC_PANDA_N,
           names[0], names[TVSMC_PANDA_N - 1], TVSMC_PANDA_TICK_COUNT, worst);
    return !(worst <= 1.0);
}
