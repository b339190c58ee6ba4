#!/usr/bin/env python3
"""Code size by origin and a static stack estimate of examples/c's firmware loop on a Cortex-M4F.

    make -C examples/c thumbv7em [THUMB_OPT=s] BUILD=DIR
    python3 tools/thumbv7em_report.py DIR/thumbv7em-O2

Reads what `make thumbv7em` left in that directory (docs/c.md, "Cortex-M4"):

1. Size by origin: every input section the linker placed in `.text`, `.rodata` and
   `.ARM.exidx` (the link map, `firmware_loop.map`), summed by origin (a function by the first
   crate of its mangled path, anything else by its object): the
   generated gains of Panda (the crate's `gains_from_jets*` functions), the rest of the crate
   (`Controller`, the C ABI, the panic handler, its constants), tvsmc-controller, core, the libm
   crate, compiler-builtins (soft-float f64, mem*, the math symbols the C side calls), newlib's
   libm and libgcc (if any member is linked), the loop's object and the start-up code.
2. The static worst-case stack from `tvsmc_panda_step` and `tvsmc_panda_init`: the frame of
   each function from rustc's `-Z emit-stack-sizes` (the `.stack_sizes` section the linker
   script keeps: address, ULEB128 bytes) and gcc's `-fstack-usage` (`*.su`); the call graph from
   `arm-none-eabi-objdump -d` (`bl` adds the callee's worst case to the caller's frame, a `b` to
   the start of another function is a tail call and replaces it). Indirect calls (`blx rN`)
   are followed to every function in the vtables the caller loads (movw/movt of a .rodata
   address; an over-approximation) and the callers named. A function with no recorded frame counts 0 and is named.

Needs arm-none-eabi-objdump. The tests do not use this script.
"""

import os
import re
import struct
import subprocess
import sys
from collections import defaultdict


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


CRATES = {
    "tvsmc_panda_controller": "the crate (Controller, capi, panic handler)",
    "tvsmc_controller": "tvsmc-controller (laws, observer, tracker)",
    "core": "core",
    "rustc_std_workspace_core": "core",
    "libm": "libm crate",
    "compiler_builtins": "compiler-builtins (soft-float f64, mem*, fmax)",
}
GAINS = "generated gains (gains_from_jets*)"


def origin(member, name):
    """The origin of an input section: `member` is the map's file, `name` the section's.

    A function's section is named after its mangled path, and the first crate in that path is
    its origin (generic code of tvsmc-controller or core is instantiated in the crate's
    objects, so the object alone would count it as the crate's); other sections (constants,
    C and libgcc code) go by the object they came from."""
    if "gains_from_jets" in name:
        return GAINS
    m = re.search(r"(?:\d|\$LT\$|\.\.)(" + "|".join(CRATES) + r")(?:\d|\.\.|\$)", name)
    if m:
        return CRATES[m.group(1)]
    base = os.path.basename(member)
    m = re.search(r"\((\w+?)-[0-9a-f]{16}\.", base)
    if m and m.group(1) in CRATES:
        return CRATES[m.group(1)]
    if base.startswith("libm.a("):
        return "newlib libm"
    if base.startswith("libgcc.a("):
        return "libgcc"
    if base.startswith("libc.a("):
        return "newlib libc"
    if base == "firmware_loop.o":
        return "firmware_loop.o (loop + ticks table)"
    if base == "startup.o":
        return "startup.o (harness)"
    return base


def map_sections(path):
    """(output section, input section name, address, size, file) from a GNU ld map."""
    out, rows, pending = None, [], None
    started = False
    for line in open(path):
        if line.startswith("Linker script and memory map"):
            started = True
            continue
        if not started:
            continue
        m = re.match(r"^(\.\S+)\s", line)
        if m and not line.startswith(" "):
            out = m.group(1)
            pending = None
            continue
        m = re.match(r"^ (\.\S+|\*\*\S+|COMMON)\s*$", line)
        if m:
            pending = m.group(1)
            continue
        m = re.match(r"^ (\.\S+|COMMON)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$", line)
        if m:
            rows.append((out, m.group(1), int(m.group(2), 16), int(m.group(3), 16), m.group(4)))
            pending = None
            continue
        m = re.match(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$", line)
        if m and pending:
            rows.append((out, pending, int(m.group(1), 16), int(m.group(2), 16), m.group(3)))
            pending = None
            continue
        pending = None
    return rows


def size_by_origin(map_path):
    sums = defaultdict(lambda: defaultdict(int))
    for out, name, _addr, size, member in map_sections(map_path):
        if out in (".text", ".rodata", ".ARM.exidx") and size:
            sums[origin(member, name)][out] += size
    return sums


def elf_section(path, wanted, with_addr=False):
    """The bytes of one section of a little-endian ELF32 file (and its address)."""
    data = open(path, "rb").read()
    shoff, = struct.unpack_from("<I", data, 0x20)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x2E)
    headers = [struct.unpack_from("<IIIIIIIIII", data, shoff + i * shentsize) for i in range(shnum)]
    strtab = headers[shstrndx]
    for h in headers:
        name = data[strtab[4] + h[0]:data.index(b"\0", strtab[4] + h[0])].decode()
        if name == wanted:
            return (data[h[4]:h[4] + h[5]], h[3]) if with_addr else data[h[4]:h[4] + h[5]]
    return (b"", 0) if with_addr else b""


def rust_frames(elf):
    """{address: bytes} from rustc's .stack_sizes (u32 address, ULEB128 size)."""
    raw, frames, i = elf_section(elf, ".stack_sizes"), {}, 0
    while i + 4 <= len(raw):
        addr, = struct.unpack_from("<I", raw, i)
        i += 4
        size, shift = 0, 0
        while True:
            b = raw[i]
            i += 1
            size |= (b & 0x7F) << shift
            shift += 7
            if b < 0x80:
                break
        frames[addr & ~1] = size
    return frames


def c_frames(directory):
    """{function: bytes} from gcc's -fstack-usage files."""
    frames = {}
    for f in os.listdir(directory):
        if f.endswith(".su"):
            for line in open(os.path.join(directory, f)):
                loc, size, _kind = line.rstrip("\n").split("\t")
                frames[loc.rsplit(":", 1)[1]] = int(size)
    return frames


VTABLE_WORDS = 16


def disassemble(elf):
    """{function: (start, [callee], [tail callee], [indirect call instruction])}.

    A function with an indirect call (a `dyn Law` method, a formatter) gets as callees the
    functions whose addresses are in the first VTABLE_WORDS words of .rodata at each address
    it builds with a movw/movt pair: the vtables it reads. That over-approximates the targets
    (a worst case may only count too much)."""
    text = run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", elf])
    rodata, ro_addr = elf_section(elf, ".rodata", with_addr=True)
    funcs, cur = {}, None
    starts, consts, lo = {}, defaultdict(set), {}
    for line in text.splitlines():
        m = re.match(r"^([0-9a-f]+) <(.+)>:$", line)
        if m:
            cur = m.group(2)
            starts[int(m.group(1), 16)] = cur
            funcs[cur] = (int(m.group(1), 16), [], [], [])
            continue
        if cur is None:
            continue
        m = re.match(r"^\s+([0-9a-f]+):\s+(\S+)\s+(.*)$", line)
        if not m:
            continue
        op, args = m.group(2), m.group(3)
        k = re.match(r"^(r\d+|sl|fp|ip), #(\d+)", args)
        if op == "movw" and k:
            lo[k.group(1)] = int(k.group(2))
        elif op == "movt" and k and k.group(1) in lo:
            consts[cur].add(int(k.group(2)) << 16 | lo.pop(k.group(1)))
        t = re.match(r"^([0-9a-f]+) <([^>+]+)>", args)
        if op in ("bl", "blx") and t:
            funcs[cur][1].append(t.group(2))
        elif op in ("blx",):
            funcs[cur][3].append(f"{m.group(1)}: blx {args}")
        elif re.match(r"^b(\.w|\.n)?$|^b(eq|ne|cs|cc|mi|pl|vs|vc|hi|ls|ge|lt|gt|le)(\.w|\.n)?$", op) and t:
            if t.group(2) != cur and int(t.group(1), 16) in starts:
                funcs[cur][2].append(t.group(2))
        elif op == "bx" and not args.startswith("lr"):
            funcs[cur][3].append(f"{m.group(1)}: bx {args}")
    for fn, (_start, calls, _tails, ind) in funcs.items():
        if not ind:
            continue
        for c in consts[fn]:
            off = c - ro_addr
            for i in range(VTABLE_WORDS):
                if 0 <= off + 4 * i <= len(rodata) - 4:
                    w, = struct.unpack_from("<I", rodata, off + 4 * i)
                    if w & 1 and (w & ~1) in starts:
                        calls.append(starts[w & ~1])
    return funcs


def worst_stack(funcs, frame, root, exclude=""):
    """The deepest path from root; functions whose name contains `exclude` are left out."""
    memo, missing, indirect = {}, set(), set()

    def visit(fn, stack):
        if fn in memo:
            return memo[fn]
        if fn in stack:
            raise RuntimeError(f"recursion through {fn}")
        start, calls, tails, ind = funcs[fn]
        if ind:
            indirect.add(fn)
        f = frame(fn, start)
        if f is None:
            missing.add(fn)
            f = 0
        best = (f, [(fn, f)])
        for c in calls:
            if c in funcs and not (exclude and exclude in c):
                d, path = visit(c, stack | {fn})
                if f + d > best[0]:
                    best = (f + d, [(fn, f)] + path)
        for c in tails:
            if c in funcs and not (exclude and exclude in c):
                d, path = visit(c, stack | {fn})
                if d > best[0]:
                    best = (d, [(fn, 0)] + path)
        memo[fn] = best
        return best

    return visit(root, frozenset()), missing, indirect


def demangle(names):
    out = run(["arm-none-eabi-c++filt"] + list(names)).splitlines()
    return [re.sub(r"::h[0-9a-f]{16}$", "", n) for n in out]


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "examples/c/build/thumbv7em-O2"
    elf = os.path.join(d, "firmware_loop.elf")
    sums = size_by_origin(os.path.join(d, "firmware_loop.map"))
    print(f"size by origin ({elf}; .text + .rodata + .ARM.exidx, from the link map):")
    total = 0
    for name, parts in sorted(sums.items(), key=lambda kv: -sum(kv[1].values())):
        s = sum(parts.values())
        total += s
        detail = ", ".join(f"{k} {v}" for k, v in sorted(parts.items()))
        print(f"  {s:8d} B  {name}  ({detail})")
    print(f"  {total:8d} B  total")

    rust, c = rust_frames(elf), c_frames(d)
    funcs = disassemble(elf)

    def frame(fn, start):
        if start in rust:
            return rust[start]
        return c.get(fn)

    print("static stack (rustc -Z emit-stack-sizes, gcc -fstack-usage; call graph from objdump):")
    # rem_pio2_large: sinf/cosf's reduction of |x| >~ 2^28 pi/2, which the gains never pass.
    for root, exclude in (("tvsmc_panda_step", ""), ("tvsmc_panda_step", "rem_pio2_large"),
                          ("tvsmc_panda_init", ""), ("main", "")):
        (depth, path), missing, indirect = worst_stack(funcs, frame, root, exclude)
        names = demangle([p[0] for p in path])
        chain = " -> ".join(f"{n} {b}" for n, (_, b) in zip(names, path))
        without = f" (without {exclude})" if exclude else ""
        print(f"  {root}{without}: {depth} B: {chain}")
        if missing:
            print(f"    no recorded frame (counted 0): {', '.join(demangle(sorted(missing)))}")
        if indirect:
            print(f"    indirect calls (followed through the vtables they load), in: "
                  f"{', '.join(demangle(sorted(indirect)))}")


if __name__ == "__main__":
    main()
