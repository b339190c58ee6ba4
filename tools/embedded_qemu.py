#!/usr/bin/env python3
"""examples/embedded's controller on a Cortex-M4F under QEMU: measured and static stack.

    python3 tools/embedded_qemu.py [--opt s,3] [--ticks 2000]

The thumbv7em counterpart of tools/embedded_report.py's x86_64 stack estimate, with the
toolchain and the harness of docs/c.md, "Cortex-M4" (Debian's rustc 1.85 with -Z build-std=core,
arm-none-eabi-gcc, qemu-system-arm; examples/c/thumbv7em/ for the start-up code, the stack
painting and the linker script):

1. Writes a harness crate under $CARGO_TARGET_DIR/embedded-report/harness-qemu (default
   target/), a `staticlib` that depends on the example with `panic-handler` and exports
   `harness_new` (`Controller::new(PAPER_S2)` into a static) and `harness_step(t, dx)` (one
   `Controller::step` at the reference `reference_at(t)` moved by dx rad, false on a fault).
   Profile: release, `panic = "abort"`, `codegen-units = 1`, opt-level s and 3, built for
   thumbv7em-none-eabihf with `-Z emit-stack-sizes`.
2. A C driver (written beside it) calls `harness_new`, `after_init()` (examples/c/thumbv7em/
   stack.h), then `harness_step` every 1 ms for --ticks ticks (dx = 0.01 rad on every other
   tick); linked with startup.c and mps2-an386.ld as the firmware loop is, and run on
   `qemu-system-arm -M mps2-an386`: the painted stack of `new` and of the ticks.
3. The static worst case from `Controller::step` and `Controller::new` as
   tools/thumbv7em_report.py computes it (rustc's frames, objdump's call graph).

Needs the packages of docs/c.md's "Cortex-M4". The tests do not use this script.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import thumbv7em_report as tr  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLE = os.path.join(ROOT, "examples", "embedded")
HARNESS = os.path.join(ROOT, "examples", "c", "thumbv7em")
THUMB = "thumbv7em-none-eabihf"
ARCH = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"]

TOML = f"""[package]
name = "harness-qemu"
version = "0.0.0"
edition = "2021"
publish = false

[workspace]

[lib]
crate-type = ["staticlib"]

[dependencies]
tvsmc-embedded-example = {{ path = "{EXAMPLE}", features = ["panic-handler"] }}

[profile.release]
panic = "abort"
codegen-units = 1
debug = false
"""

LIB = """#![no_std]
use core::cell::UnsafeCell;
use tvsmc_embedded_example::{Controller, PAPER_S2};

struct Slot(UnsafeCell<Option<Controller>>);
// One thread: the driver's main.
unsafe impl Sync for Slot {}
static CTL: Slot = Slot(UnsafeCell::new(None));

#[no_mangle]
pub extern "C" fn harness_new() -> bool {
    let c = unsafe { &mut *CTL.0.get() };
    *c = Controller::new(PAPER_S2).ok();
    c.is_some()
}

#[no_mangle]
pub extern "C" fn harness_step(t: f64, dx: f32) -> bool {
    let Some(c) = (unsafe { &mut *CTL.0.get() }).as_mut() else { return false };
    let Some(xs) = c.reference_at(t) else { return false };
    let tau = c.step(t, [xs[0] + dx, xs[1] - dx, xs[2], xs[3]]);
    c.fault().is_none() && tau.iter().all(|v| v.is_finite())
}
"""

DRIVER = """#include "stack.h"
#include <stdbool.h>

bool harness_new(void);
bool harness_step(double t, float dx);

int main(void) {
    unsigned long k;
    int bad = 0;
    if (!harness_new()) return 2;
    after_init();
    for (k = 0; k < TICKS; k++) bad |= !harness_step((double)k * 1e-3, (k & 1) ? 0.01f : 0.0f);
    return bad;
}
"""


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def build(d, opt):
    env = dict(os.environ)
    env.update({
        "RUSTC": "/usr/bin/rustc",
        "RUSTC_BOOTSTRAP": "1",
        "CARGO_TARGET_DIR": os.path.join(d, "target", opt),
        "CARGO_PROFILE_RELEASE_OPT_LEVEL": opt,
        "RUSTFLAGS": f"-Zemit-stack-sizes --remap-path-prefix={ROOT}=tvsmc",
    })
    run(["/usr/bin/cargo", "build", "--release", "--quiet", "--target", THUMB,
         "-Zbuild-std=core"], cwd=d, env=env)
    return os.path.join(env["CARGO_TARGET_DIR"], THUMB, "release", "libharness_qemu.a")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--opt", default="s,3", help="opt-levels, comma-separated (default s,3)")
    ap.add_argument("--ticks", type=int, default=2000, help="ticks of 1 ms (default 2000)")
    args = ap.parse_args()
    for tool in ("/usr/bin/rustc", "/usr/bin/cargo", "arm-none-eabi-gcc", "qemu-system-arm"):
        if not shutil.which(tool):
            sys.exit(f"{tool} missing: see docs/c.md, 'Cortex-M4 (thumbv7em-none-eabihf)'")
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    d = os.path.join(target, "embedded-report", "harness-qemu")
    os.makedirs(os.path.join(d, "src"), exist_ok=True)
    for path, text in (("Cargo.toml", TOML), ("src/lib.rs", LIB), ("driver.c", DRIVER)):
        with open(os.path.join(d, path), "w") as f:
            f.write(text)
    shutil.copy(os.path.join(ROOT, "Cargo.lock"), os.path.join(d, "Cargo.lock"))

    print("# tvsmc-embedded-example on thumbv7em-none-eabihf (QEMU mps2-an386)\n")
    for opt in args.opt.split(","):
        lib = build(d, opt)
        out = os.path.join(d, f"O{opt}")
        os.makedirs(out, exist_ok=True)
        cflags = ARCH + [f"-O{'s' if opt == 's' else '2'}", "-ffunction-sections",
                         "-fstack-usage", f"-I{HARNESS}"]
        objs = []
        for src, name in ((os.path.join(d, "driver.c"), "driver.o"),
                          (os.path.join(HARNESS, "startup.c"), "startup.o")):
            obj = os.path.join(out, name)
            run(["arm-none-eabi-gcc", "-std=gnu11", "-Wall", "-Wextra", "-Werror",
                 f"-DTICKS={args.ticks}"] + cflags + ["-c", src, "-o", obj])
            objs.append(obj)
        elf = os.path.join(out, "harness.elf")
        run(["arm-none-eabi-gcc"] + ARCH + ["-nostdlib", "-T", os.path.join(HARNESS, "mps2-an386.ld"),
             "-Wl,--gc-sections", "-Wl,--no-warn-execstack", f"-Wl,-Map={elf[:-4]}.map"]
            + objs + [lib, "-lm", "-lgcc", "-o", elf])
        q = subprocess.run(["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none",
                            "-serial", "none", "-semihosting", "-kernel", elf],
                           capture_output=True, text=True, timeout=600)
        lines = {m.group(1): int(m.group(2))
                 for m in re.finditer(r"^stack: (main|init|loop|main's frame) (\d+) B", q.stderr, re.M)}
        if q.returncode != 0 or len(lines) != 4:
            sys.exit(f"QEMU exit {q.returncode}:\n{q.stderr}")
        text = run(["arm-none-eabi-size", "-A", elf]).stdout
        sizes = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\.\w+)\s+(\d+)", text, re.M)}
        print(f"opt-level {opt} (C -O{'s' if opt == 's' else '2'}): {args.ticks} ticks ok; "
              f".text {sizes.get('.text', 0)} B, .rodata {sizes.get('.rodata', 0)} B (new, step, "
              f"reference_at, the harness)")
        frame = lines["main's frame"]
        print(f"  measured (painted): harness_new {lines['init'] - frame} B, the ticks "
              f"{lines['loop']} B (below the driver's {frame}-byte main)")
        frames, cframes = tr.rust_frames(elf), tr.c_frames(out)
        funcs = tr.disassemble(elf)

        def frame_of(fn, start):
            return frames.get(start, cframes.get(fn))

        names = dict(zip(tr.demangle(list(funcs)), funcs))
        for label, pattern in (("harness_step", "harness_step"), ("harness_new", "harness_new"),
                               ("Controller::step", "tvsmc_embedded_example::Controller::step"),
                               ("Controller::new", "tvsmc_embedded_example::Controller::new")):
            hits = [n for dn, n in names.items() if dn == pattern or dn.startswith(pattern + "<")]
            if not hits:
                print(f"  static {label}: not a separate function (inlined)")
                continue
            shown = None
            # rem_pio2_large: sincosf's reduction of |x| >~ 2^28 pi/2, never reached here.
            for exclude in ("", "rem_pio2_large"):
                (depth, path), missing, _ind = tr.worst_stack(funcs, frame_of, hits[0], exclude)
                if depth == shown:
                    continue
                shown = depth
                chain = " -> ".join(f"{n} {b}" for n, (_, b) in zip(tr.demangle([p[0] for p in path]), path))
                without = f" without {exclude}" if exclude else ""
                print(f"  static {label}{without}: {depth} B: {chain}")
                if missing:
                    print(f"    no recorded frame (counted 0): {', '.join(tr.demangle(sorted(missing)))}")


if __name__ == "__main__":
    try:
        main()
    except subprocess.CalledProcessError as e:
        sys.stderr.write(f"{' '.join(e.cmd)} failed:\n{e.stderr or ''}\n")
        sys.exit(1)
