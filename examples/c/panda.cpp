// Panda's controller from C++17 through the header-only wrapper (examples/c, docs/c.md): the 40
// ticks `tvsmc serve` recorded for the generated crate (its tests/c/ticks.h) through
// tvsmc_panda::Controller. Exit 0 when every τ and σ agrees to the self-check's tolerance.
//     make -C examples/c
#include "tvsmc_panda_controller.hpp"
#include "ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace {

// The largest error of got against e, in tolerances of max(|e_i|, FLOOR max_j |e_j|).
double error(const tvsmc_panda::Joints &got, const double *e, double tol) {
    double scale = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < tvsmc_panda::N; i++) scale = std::max(scale, std::fabs(e[i]));
    for (std::size_t i = 0; i < tvsmc_panda::N; i++) {
        double r = std::fabs(got[i] - e[i]) / (tol * std::max(std::fabs(e[i]), TVSMC_PANDA_FLOOR * scale));
        if (!(r <= worst)) worst = r;  // a NaN is the worst
    }
    return worst;
}

tvsmc_panda::Joints joints(const double *v) {
    tvsmc_panda::Joints j{};
    std::copy(v, v + tvsmc_panda::N, j.begin());
    return j;
}

}  // namespace

int main() {
    tvsmc_panda::Controller ctrl;  // the config's values; its memory is inside the object
    if (!ctrl.ok()) {
        std::fprintf(stderr, "init: %s\n", tvsmc_panda::to_string(ctrl.status()));
        return 1;
    }
    tvsmc_panda::Joints tau{}, sigma{};
    double worst = 0.0;
    for (const tvsmc_panda_tick &x : TVSMC_PANDA_TICKS) {
        tvsmc_panda::Status s = x.has_qd ? ctrl.step(x.t, joints(x.q), joints(x.qd), tau, &sigma)
                                         : ctrl.step(x.t, joints(x.q), tau, &sigma);
        if (s != tvsmc_panda::Status::ok) {
            std::fprintf(stderr, "t = %g s: %s\n", x.t, tvsmc_panda::to_string(s));
            return 1;
        }
        worst = std::max({worst, error(tau, x.tau, TVSMC_PANDA_TOL_TAU),
                          error(sigma, x.sigma, TVSMC_PANDA_TOL_SIGMA)});
    }
    std::printf("C++: %zu joints (%s … %s), %d ticks, worst error %.3g of the tolerance\n",
                tvsmc_panda::N, tvsmc_panda::joint_names[0], tvsmc_panda::joint_names[tvsmc_panda::N - 1],
                TVSMC_PANDA_TICK_COUNT, worst);
    return !(worst <= 1.0);
}
