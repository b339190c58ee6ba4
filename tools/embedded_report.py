#!/usr/bin/env python3
"""Code size and worst-case stack of examples/embedded (`tvsmc-embedded-example`).

    python3 tools/embedded_report.py [--opt s,3] [--no-thumb]

What it does (examples/embedded/README.md has the figures and the method):

1. Writes two tiny harness crates under $CARGO_TARGET_DIR/embedded-report/ (default
   target/embedded-report/), outside the workspace, that depend on the example with its
   `panic-handler` feature and export `extern "C"` entry points (the example itself forbids
   unsafe code, so it cannot `#[no_mangle]`): `tvsmc_step` (calls `Controller::step`) and,
   in the "step + new" variant, `tvsmc_new` (`Controller::new(PAPER_S2)`). Profile: release,
   `panic = "abort"`, `codegen-units = 1`, opt-level s and 3.
2. Host x86_64: builds the harness as a `cdylib`, so the linker's `--gc-sections` keeps exactly
   what the entry points reach (libc's `memcpy`/`memset`, if called, stay outside it). Prints
   the `.text` size (`size -A`) and the bytes of the function symbols in `.text` (`nm -S`) by
   origin.
3. The worst-case stack of `Controller::step` (and of the `tvsmc_step` wrapper), a static
   estimate from `objdump -d --no-show-raw-insn`: per function, the frame is 8 (the return
   address) + 8 per `push` + every `sub $N,%rsp`; a `call` adds the callee's worst case to the
   caller's frame, a tail `jmp` to another function replaces the caller's frame. Max over the
   call graph; recursion and indirect calls are reported (none are expected).
4. thumbv7em-none-eabihf (Cortex-M4F), only if that target is installed: links the harness as
   a `no_main` binary with rust-lld (`-e tvsmc_step`, `--gc-sections`) and prints its `.text`.

Needs cargo, binutils (size, nm, objdump) and, for step 4, the installed target. The tests do
not use this script.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
from collections import defaultdict

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLE = os.path.join(ROOT, "examples", "embedded")
THUMB = "thumbv7em-none-eabihf"

STEP = """
#[no_mangle]
pub extern "C" fn tvsmc_step(ctl: &mut Controller, t: f64, x: &[f32; 4], tau: &mut [f32; 2]) {
    *tau = ctl.step(t, *x);
}
"""
NEW = """
#[no_mangle]
pub extern "C" fn tvsmc_new(out: &mut Option<Controller>) -> bool {
    *out = Controller::new(PAPER_S2).ok();
    out.is_some()
}
"""


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout


def target_dir():
    return os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))


def write_harness(name, kind, with_new):
    """A crate `name` under target/embedded-report: `kind` is "cdylib" or "bin"."""
    d = os.path.join(target_dir(), "embedded-report", name)
    os.makedirs(os.path.join(d, "src"), exist_ok=True)
    lib = "[lib]\ncrate-type = [\"cdylib\"]\n" if kind == "cdylib" else ""
    toml = f"""[package]
name = "{name}"
version = "0.0.0"
edition = "2021"
publish = false

[workspace]

{lib}
[dependencies]
tvsmc-embedded-example = {{ path = "{EXAMPLE}", features = ["panic-handler"] }}

[profile.release]
panic = "abort"
codegen-units = 1
debug = false
"""
    head = "#![no_std]\n" + ("#![no_main]\n" if kind == "bin" else "")
    head += "#[allow(unused_imports)]\nuse tvsmc_embedded_example::{Controller, PAPER_S2};\n"
    src = head + STEP + (NEW if with_new else "")
    main = os.path.join(d, "src", "lib.rs" if kind == "cdylib" else "main.rs")
    for path, text in [(os.path.join(d, "Cargo.toml"), toml), (main, src)]:
        with open(path, "w") as f:
            f.write(text)
    shutil.copy(os.path.join(ROOT, "Cargo.lock"), os.path.join(d, "Cargo.lock"))
    return d


def build(d, opt, extra=(), target=None):
    env = dict(os.environ)
    env["CARGO_TARGET_DIR"] = os.path.join(target_dir(), "embedded-report", "build")
    env["CARGO_PROFILE_RELEASE_OPT_LEVEL"] = opt
    cmd = ["cargo", "rustc", "--release", "--quiet"]
    if target:
        cmd += ["--target", target]
    cmd += ["--"] + list(extra)
    subprocess.run(cmd, check=True, cwd=d, env=env)
    out = os.path.join(env["CARGO_TARGET_DIR"], target or "", "release")
    return out


def section_size(path, name, size_tool="size"):
    for line in run([size_tool, "-A", path]).splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0] == name:
            return int(parts[1])
    return 0


def text_symbols(path, nm="nm"):
    """{mangled: (size, demangled)} of the function symbols in .text."""
    raw = run([nm, "-S", "--defined-only", path]).splitlines()
    dem = run([nm, "-S", "-C", "--defined-only", path]).splitlines()
    out = {}
    for r, d in zip(raw, dem):
        p = r.split(maxsplit=3)
        if len(p) == 4 and p[2] in "tTwW":
            out[p[3]] = (int(p[1], 16), d.split(maxsplit=3)[3])
    return out


def origin(demangled):
    if demangled.startswith(("tvsmc_step", "tvsmc_new")) or "tvsmc_embedded_example" in demangled:
        return "example (Controller + generated gains)"
    if "rust_begin_unwind" in demangled:  # the example's #[panic_handler]
        return "example (Controller + generated gains)"
    if "tvsmc_controller" in demangled:
        return "tvsmc-controller (laws)"
    if "libm::" in demangled:
        return "libm"
    if "compiler_builtins" in demangled or demangled.startswith(("__aeabi", "__", "mem")):
        return "compiler-builtins"
    if "core::" in demangled or demangled.startswith("<"):
        return "core (panic and fmt paths)"
    return "other (C-named symbols: crt glue, fmax)"


def by_origin(symbols, names):
    sums = defaultdict(int)
    for n in names:
        size, dem = symbols[n]
        sums[origin(dem)] += size
    return sums


INSN = re.compile(r"^\s*[0-9a-f]+:\s+(\S+)\s*(.*)$")
HEADER = re.compile(r"^([0-9a-f]+) <(.+)>:$")
TARGET = re.compile(r"<([^>+]+)(\+0x[0-9a-f]+)?>")
GOT_SLOT = re.compile(r"#\s*([0-9a-f]+)\b")


def got_targets(path, starts):
    """{GOT slot address: function name}: in a cdylib, calls into other crates' functions go
    through the GOT (`call *0x..(%rip)`); the dynamic relocations say what each slot holds."""
    slots = {}
    for line in run(["objdump", "-R", path]).splitlines():
        p = line.split()
        if len(p) != 3 or not re.fullmatch(r"[0-9a-f]+", p[0]):
            continue
        addr = int(p[0], 16)
        if p[1].endswith("RELATIVE"):
            target = int(p[2].split("+")[-1], 16)
            slots[addr] = starts.get(target, f"0x{target:x}")
        else:
            slots[addr] = p[2]
    return slots


def disassemble(path):
    """{function: {"frame": bytes, "calls": set, "tails": set, "indirect": int, "align": bool}}."""
    lines = run(["objdump", "-d", "--no-show-raw-insn", path]).splitlines()
    starts = {int(m.group(1), 16): m.group(2) for m in map(HEADER.match, lines) if m}
    got = got_targets(path, starts)
    funcs, cur, regs = {}, None, {}
    for line in lines:
        m = HEADER.match(line)
        if m:
            cur, regs = m.group(2), {}
            funcs[cur] = {"frame": 8, "calls": set(), "tails": set(), "indirect": 0, "align": False}
            continue
        m = INSN.match(line)
        if not (m and cur):
            continue
        op, args = m.group(1), m.group(2)
        f = funcs[cur]
        # A GOT slot loaded into a register (`mov 0x..(%rip),%r14  # 9ab8`), called later as
        # `call *%r14`: the register holds that function (a linear scan of the function).
        load = re.match(r"0x[0-9a-f]+\(%rip\),(%\w+)\s*#\s*([0-9a-f]+)", args)
        if op.startswith("mov") and load and int(load.group(2), 16) in got:
            regs[load.group(1)] = got[int(load.group(2), 16)]
            continue
        copy = re.fullmatch(r"(%\w+),(%\w+)", args)
        if op.startswith("mov") and copy and copy.group(1) in regs:
            regs[copy.group(2)] = regs[copy.group(1)]
            continue
        dest = args.split("#")[0].strip().rsplit(",", 1)[-1]
        if not op.startswith(("call", "j", "push", "cmp", "test")):
            regs.pop(dest, None)  # overwritten
        if op.startswith("push"):
            f["frame"] += 8
        elif op.startswith("sub") and args.endswith(",%rsp"):
            imm = re.match(r"\$0x([0-9a-f]+),%rsp", args)
            if imm:
                f["frame"] += int(imm.group(1), 16)
            else:
                f["indirect"] += 1  # a variable-size frame: reported
        elif op.startswith("and") and args.endswith(",%rsp"):
            f["align"] = True
        elif op.startswith("call") or op.startswith("j"):
            is_call = op.startswith("call")
            if args.startswith("*"):
                # Through the GOT: `call *0x3d98(%rip)  # 64a0 <_DYNAMIC+0x180>`, or a
                # register loaded from it.
                slot = GOT_SLOT.search(args)
                name = got.get(int(slot.group(1), 16)) if slot else regs.get(args[1:].strip())
                if name is None:
                    # `jmp *%rax` without a GOT load is a jump table (a `match`), inside
                    # the function; an unknown `call *` is reported.
                    if is_call:
                        f["indirect"] += 1
                elif is_call:
                    f["calls"].add(name)
                else:
                    f["tails"].add(name)
                continue
            t = TARGET.search(args)
            if t and is_call:
                f["calls"].add(t.group(1))
            elif t and t.group(1) != cur:
                f["tails"].add(t.group(1))
    return funcs


def worst_stack(funcs, root, exclude=()):
    """(worst bytes from the entry of `root`, the path, recursion found, indirect calls), not
    entering functions whose name contains a string of `exclude`."""
    memo, on_path, notes = {}, set(), {"recursion": [], "indirect": [], "external": set()}

    def visit(fn):
        if any(e in fn for e in exclude):
            return (0, [])
        if fn in memo:
            return memo[fn]
        if fn not in funcs:
            # A PLT stub or outside the binary (libc): its return address only.
            notes["external"].add(fn)
            return (8, [fn])
        if fn in on_path:
            notes["recursion"].append(fn)
            return (0, [fn + " (recursion)"])
        on_path.add(fn)
        f = funcs[fn]
        if f["indirect"]:
            notes["indirect"].append(fn)
        best = (f["frame"], [fn])
        for g in f["calls"]:
            s, p = visit(g)
            if f["frame"] + s > best[0]:
                best = (f["frame"] + s, [fn] + p)
        for g in f["tails"]:
            s, p = visit(g)
            if s > best[0]:
                best = (s, [fn + " (tail call)"] + p)
        on_path.discard(fn)
        memo[fn] = best
        return best

    total, path = visit(root)
    return total, path, notes


def reachable(funcs, root):
    seen, todo = set(), [root]
    while todo:
        fn = todo.pop()
        if fn in seen or fn not in funcs:
            continue
        seen.add(fn)
        todo += list(funcs[fn]["calls"] | funcs[fn]["tails"])
    return seen


def find(symbols, suffix):
    return [n for n, (_, d) in symbols.items() if d == suffix]


def host_report(opt, with_new):
    name = "harness-host-new" if with_new else "harness-host"
    d = write_harness(name, "cdylib", with_new)
    out = build(d, opt)
    so = os.path.join(out, f"lib{name.replace('-', '_')}.so")
    symbols = text_symbols(so)
    text = section_size(so, ".text")
    sums = by_origin(symbols, symbols)
    return so, symbols, text, sums


def thumb_installed():
    sysroot = run(["rustc", "--print", "sysroot"]).strip()
    return os.path.isdir(os.path.join(sysroot, "lib", "rustlib", THUMB))


def fmt_sums(sums):
    return ", ".join(f"{k} {v}" for k, v in sorted(sums.items(), key=lambda kv: -kv[1]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--opt", default="s,3", help="opt-levels, comma-separated (default s,3)")
    ap.add_argument("--no-thumb", action="store_true", help=f"skip {THUMB}")
    args = ap.parse_args()
    opts = args.opt.split(",")

    print("# tvsmc-embedded-example: code size and stack\n")
    print("## Host x86_64 (cdylib, --gc-sections: what the entry points reach)\n")
    for opt in opts:
        for with_new in (False, True):
            so, symbols, text, sums = host_report(opt, with_new)
            what = "step + new" if with_new else "step only"
            print(f"opt-level {opt}, {what}: .text {text} bytes; function symbols: {fmt_sums(sums)}")
            if with_new:
                continue
            funcs = disassemble(so)
            step = find(symbols, "tvsmc_embedded_example::Controller::step")
            roots = [("Controller::step", step[0] if step else None), ("tvsmc_step", "tvsmc_step")]
            for label, root in roots:
                if root is None or root not in funcs:
                    print(f"  {label}: not a separate function (inlined)")
                    continue
                reach = reachable(funcs, root)
                rsums = by_origin(symbols, [n for n in reach if n in symbols])
                total, path, notes = worst_stack(funcs, root)
                shown = " -> ".join(f"{symbols.get(p, (0, p))[1]} [{funcs[p]['frame'] if p in funcs else 8}]" for p in path)
                print(f"  {label}: reaches {len(reach)} functions, {sum(rsums.values())} bytes ({fmt_sums(rsums)})")
                print(f"  {label}: worst-case stack {total} bytes (x86_64 host estimate)")
                print(f"    deepest path (frame bytes): {shown}")
                # sincosf reduces its argument with rem_pio2_large only for |x| ≥ 2^28·π/2 or
                # so; the generated code calls it on 2π·phase/P ∈ [0, 2π).
                small, spath, _ = worst_stack(funcs, root, exclude=("rem_pio2_large",))
                sshown = " -> ".join(symbols.get(p, (0, p))[1] for p in spath)
                print(f"  {label}: without libm's large-argument reduction (rem_pio2_large, "
                      f"unreachable for sincosf's argument in [0, 2π)): {small} bytes via {sshown}")
                print(
                    f"    recursion: {notes['recursion'] or 'none'}; indirect calls or variable frames: "
                    f"{notes['indirect'] or 'none'}; outside the binary: {sorted(notes['external']) or 'none'}"
                )
    if args.no_thumb:
        return
    print(f"\n## {THUMB} (no_main binary, rust-lld --gc-sections)\n")
    if not thumb_installed():
        print(f"target not installed (rustup target add {THUMB}); skipped")
        return
    size_tool = shutil.which("llvm-size") or shutil.which("size")
    nm_tool = shutil.which("llvm-nm") or "nm"
    for opt in opts:
        for with_new in (False, True):
            name = "harness-thumb-new" if with_new else "harness-thumb"
            d = write_harness(name, "bin", with_new)
            link = ["-C", "link-arg=-etvsmc_step"] + (["-C", "link-arg=-utvsmc_new"] if with_new else [])
            out = build(d, opt, link, THUMB)
            elf = os.path.join(out, name)
            text = section_size(elf, ".text", size_tool)
            syms = text_symbols(elf, nm_tool)
            sums = by_origin(syms, syms)
            what = "step + new" if with_new else "step only"
            print(f"opt-level {opt}, {what}: .text {text} bytes; function symbols: {fmt_sums(sums)}")


if __name__ == "__main__":
    try:
        main()
    except subprocess.CalledProcessError as e:
        sys.stderr.write(f"{' '.join(e.cmd)} failed:\n{e.stderr or ''}\n")
        sys.exit(1)
