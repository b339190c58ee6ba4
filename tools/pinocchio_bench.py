#!/usr/bin/env python3
"""Time Pinocchio (C++) on the quantities a trajectory-tracking controller needs.

Not part of the test suite: a yardstick for tvsmc's generated code, to run by hand on the machine
whose figures are to be compared.

    pip install pin==4.1.0 cmeel-eigen cmeel-urdfdom-headers
    python3 tools/pinocchio_bench.py [--robot panda|ur5] [--tvsmc target/release/tvsmc]

(The `pin` wheel ships Pinocchio's headers and libraries but not the headers of Eigen and
urdfdom-headers, which a C++ build needs: those two cmeel packages put them into the same
cmeel.prefix. The script finds everything from the installed `pinocchio` module, nothing is
hard-coded.)

What it measures. The model is Pinocchio's model of robots/<robot>.urdf (fixed base) reduced to the
chain from the root to the tip link (panda: panda_link8, ur5: tool0), every joint off that chain
(Panda's fingers) locked at q = 0 with pinocchio::buildReducedModel, as tools/pinocchio_fixtures.py
does. On 1000 random states (seeded; q uniform within the position limits, v and a uniform in
[-2, 2]), cycled through, it times per call, median (--stat min: minimum) over 11 batches of 2000
calls (the batches of the different algorithms interleaved, after one warm-up batch each), in ns:

  1. computeRNEADerivatives(model, data, q, v, a)  (dtau/dq, dtau/dv, and M in data.M)
  2. crba(model, data, q, Convention::LOCAL)         (M, upper triangle)
  3. computeMinverse(model, data, q)                 (M^-1, upper triangle)
  4. computeCoriolisMatrix(model, data, q, v)        (C)

and prints them as key=value lines, with the sums 1+3+4 (`pinocchio_sum_ns_<robot>`: without crba,
since computeRNEADerivatives also yields M) and 1+2+3+4 (`pinocchio_sum_with_crba_ns_<robot>`).
`pinocchio_sequence_ns_<robot>` is 1, 3 and 4 timed back to back on the same state, as a controller
calls them. Each call consumes a few entries of its result into a volatile sink.

Compile flags: g++ -O3 -march=native -DNDEBUG -std=c++17, plus the compile definitions of
Pinocchio's CMake targets (BOOST_MPL_LIMIT_LIST_SIZE=30, ..., PINOCCHIO_WITH_URDFDOM,
PINOCCHIO_URDFDOM_HEADERS_*_VERSION), and -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1:
the URDF parser in the wheel's libpinocchio_parsers is built for baseline x86-64 (16-byte Eigen
alignment) and allocates the Model that this program frees, so Eigen's alignment ABI must match it
(without these two the program crashes in ~Model on an AVX machine). The algorithms themselves are
instantiated from the headers in this translation unit, so they are compiled with -march=native
(AVX-512 where the machine has it, unaligned loads). That alignment costs nothing measurable: the
same algorithms on a model loaded without the library (Eigen's native 64-byte alignment) timed the
same. With --library the program defines PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION, so
computeRNEADerivatives, crba and computeCoriolisMatrix run the wheel's precompiled (baseline
x86-64) instantiations in libpinocchio_default; computeMinverse(model, data, q) has none there and
stays header code.

The binary is built in target/pinocchio-bench/ (kept between runs, rebuilt when the source or the
flags change; the first build takes a few minutes). Before printing, the script checks M and
dtau/dq of one state against Pinocchio's Python bindings.

With --tvsmc BIN it also runs `BIN bench --kv` in the same session, prints its lines that mention
panda or ur5, and, where it has `gains_generated_ns_<robot>`, prints
`ratio_generated_to_pinocchio_<robot>` = gains_generated_ns_<robot> / pinocchio_sum_ns_<robot>.

With --native it also builds tvsmc as Pinocchio is built, for this machine's CPU (RUSTFLAGS="-C
target-cpu=native", into target/pinocchio-bench/tvsmc-native), runs its bench and prints the same
lines with the prefix `native_` and `ratio_native_generated_to_pinocchio_<robot>`: the comparison
at equal instruction sets (AVX on both sides). The generated code is straight-line and about
130 KB for Panda's gains, so it runs at the rate instructions are fetched; the shorter VEX
encodings (three operands, no register copies) make it about a quarter faster.
"""
import argparse
import hashlib
import os
import pathlib
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCE = ROOT / "tools" / "pinocchio_bench.cpp"
BUILD = ROOT / "target" / "pinocchio-bench"
ROBOTS = {"panda": "panda_link8", "ur5": "tool0"}
BASE_FLAGS = ["-O3", "-march=native", "-DNDEBUG", "-std=c++17"]
# INTERFACE_COMPILE_DEFINITIONS of pinocchio::pinocchio_headers and pinocchio::pinocchio_parsers
# (lib/cmake/pinocchio/pinocchioTargets.cmake); the URDFDOM_HEADERS version is read from the file.
PINOCCHIO_DEFINES = [
    "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
    "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
    "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
    "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
    "-DPINOCCHIO_WITH_URDFDOM",
]
ABI_DEFINES = ["-DEIGEN_MAX_ALIGN_BYTES=16", "-DEIGEN_MALLOC_ALREADY_ALIGNED=1"]


def die(msg):
    sys.exit(f"pinocchio_bench: {msg}")


def find_prefix():
    """The install prefix of Pinocchio's C++ side (cmeel.prefix for the `pin` wheel)."""
    try:
        import pinocchio
    except ImportError as e:
        die(f"cannot import pinocchio ({e}); install it with `pip install pin==4.1.0`")
    here = pathlib.Path(pinocchio.__file__).resolve()
    for d in here.parents:
        if (d / "include" / "pinocchio" / "config.hpp").is_file() and (d / "lib").is_dir():
            return pinocchio, d
    die(f"no include/pinocchio/config.hpp above {here}: this pinocchio has no C++ headers "
        "(install the PyPI wheel: `pip install pin==4.1.0`)")


def find_header_dir(prefix, relative, candidates, package):
    for d in candidates:
        if (d / relative).is_file():
            return d
    # anywhere under the prefix's include/ (cmeel packages use include/<name>/...)
    for hit in sorted((prefix / "include").glob(f"**/{relative}")):
        return pathlib.Path(str(hit)[: -len(relative) - 1])
    die(f"{relative} not found (looked under {prefix / 'include'} and {[str(c) for c in candidates]});"
        f" the `pin` wheel does not ship it: `pip install {package}`")


def find_lib(prefix, name):
    libdir = prefix / "lib"
    hits = sorted(libdir.glob(f"lib{name}.so*"))
    if not hits:
        die(f"lib{name}.so not found in {libdir}")
    return libdir


def urdfdom_headers_version(prefix):
    """PINOCCHIO_URDFDOM_HEADERS_*_VERSION, as Pinocchio's CMake config sets them."""
    import re
    for pc in (prefix / "lib" / "pkgconfig").glob("urdfdom_headers*.pc"):
        m = re.search(r"^Version:\s*(\d+)\.(\d+)\.(\d+)", pc.read_text(), re.M)
        if m:
            return m.groups()
    for cm in (prefix / "lib" / "cmake").glob(
            "urdfdom_headers/urdfdom_headers-config-version.cmake"):
        m = re.search(r'PACKAGE_VERSION "(\d+)\.(\d+)\.(\d+)"', cm.read_text())
        if m:
            return m.groups()
    return None


def compile_flags(prefix, library):
    eigen = find_header_dir(prefix, "Eigen/Core",
                            [prefix / "include" / "eigen3", pathlib.Path("/usr/include/eigen3"),
                             pathlib.Path("/usr/local/include/eigen3")], "cmeel-eigen")
    urdf = find_header_dir(prefix, "urdf_model/model.h",
                           [prefix / "include" / "urdfdom_headers", prefix / "include",
                            pathlib.Path("/usr/include/urdfdom_headers")], "cmeel-urdfdom-headers")
    version = urdfdom_headers_version(prefix) or ("3", "0", "0")
    libdir = find_lib(prefix, "pinocchio_default")
    find_lib(prefix, "pinocchio_parsers")
    flags = list(BASE_FLAGS) + PINOCCHIO_DEFINES + [
        f"-DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION={version[0]}",
        f"-DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION={version[1]}",
        f"-DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION={version[2]}",
    ] + ABI_DEFINES
    if library:
        flags.append("-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION")
    flags.append("-Wno-stringop-overread")  # GCC 12's false positives in Eigen's AVX-512 code
    includes = [f"-I{prefix / 'include'}", f"-I{eigen}", f"-I{urdf}"]
    links = [f"-L{libdir}", "-lpinocchio_parsers", "-lpinocchio_default",
             f"-Wl,-rpath,{libdir}"]
    return flags, includes, links


def build(prefix, library):
    cxx = os.environ.get("CXX", "g++")
    if shutil.which(cxx) is None:
        die(f"{cxx} not found: install a C++ compiler (e.g. `apt-get install g++`)")
    flags, includes, links = compile_flags(prefix, library)
    BUILD.mkdir(parents=True, exist_ok=True)
    cmd_tail = flags + includes + [str(SOURCE)] + links
    version = subprocess.run([cxx, "--version"], capture_output=True, text=True).stdout
    key = hashlib.sha256(
        (version + "\0" + "\0".join(cmd_tail) + "\0").encode() + SOURCE.read_bytes()
    ).hexdigest()[:16]
    stem = f"pinocchio_bench-{'library' if library else 'header'}"
    exe = BUILD / f"{stem}-{key}"
    if not exe.exists():
        for old in BUILD.glob(f"{stem}-*"):  # builds from an older source or other flags
            old.unlink()
        cmd = [cxx] + cmd_tail[: len(flags) + len(includes)] + [str(SOURCE), "-o", str(exe)] + links
        print(f"# compiling {exe.relative_to(ROOT)} (takes a few minutes) ...", file=sys.stderr)
        print("# " + " ".join(cmd), file=sys.stderr)
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.stderr.write(r.stderr[-20000:])
            die(f"compilation failed (exit {r.returncode})")
    return exe, flags


def parse_kv(text):
    out = {}
    for line in text.splitlines():
        k, sep, v = line.partition("=")
        if sep:
            out[k.strip()] = v.strip()
    return out


def check(pin, kv, urdf, tip):
    """Compare the C++ program's M and dtau/dq at its first state with the Python bindings."""
    import numpy as np
    full = pin.buildModelFromUrdf(str(urdf))
    tip_id = full.getFrameId(tip)
    chain = set(full.supports[full.frames[tip_id].parentJoint])
    locked = [j for j in range(1, full.njoints) if j not in chain]
    model = pin.buildReducedModel(full, locked, pin.neutral(full))
    data = model.createData()
    vec = lambda k: np.array([float(x) for x in kv[k].split(",")])
    q, v, a = vec("check_q"), vec("check_v"), vec("check_a")
    n = model.nv
    m = pin.crba(model, data, q)
    m = np.triu(m) + np.triu(m, 1).T
    dq, _, _ = pin.computeRNEADerivatives(model, data, q, v, a)
    err_m = np.abs(vec("check_M").reshape(n, n) - m).max()
    err_d = np.abs(vec("check_dtau_dq").reshape(n, n) - dq).max()
    if int(kv["nv"]) != n or err_m > 1e-9 or err_d > 1e-9:
        die(f"C++ and Python disagree: nv {kv['nv']} vs {n}, |dM| {err_m:.3g}, "
            f"|d dtau_dq| {err_d:.3g}")
    return max(err_m, err_d)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--robot", choices=sorted(ROBOTS), default="panda")
    ap.add_argument("--tvsmc", metavar="BIN", help="also run `BIN bench --kv` and compare")
    ap.add_argument("--library", action="store_true",
                    help="time the wheel's precompiled instantiations (libpinocchio_default) "
                         "instead of the header code compiled with -march=native")
    ap.add_argument("--native", action="store_true",
                    help="also build tvsmc with -C target-cpu=native (as Pinocchio is built, "
                         "-march=native) and compare its bench too (keys native_*)")
    ap.add_argument("--states", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=11)
    ap.add_argument("--passes", type=int, default=2, help="batch = passes * states calls")
    ap.add_argument("--seed", type=int, default=20261216)
    ap.add_argument("--stat", choices=("median", "min"), default="median",
                    help="statistic over the batches (min is steadier on a busy machine)")
    args = ap.parse_args()

    binary = None
    if args.tvsmc:
        binary = pathlib.Path(args.tvsmc).resolve()
        if not binary.is_file() or not os.access(binary, os.X_OK):
            die(f"--tvsmc {args.tvsmc}: no such executable (build it with `cargo build --release --features shipped-robots`)")
    pin, prefix = find_prefix()
    exe, flags = build(prefix, args.library)
    robot, tip = args.robot, ROBOTS[args.robot]
    urdf = ROOT / "robots" / f"{robot}.urdf"
    r = subprocess.run([str(exe), str(urdf), tip, "--states", str(args.states),
                        "--repeats", str(args.repeats), "--passes", str(args.passes),
                        "--seed", str(args.seed)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stdout + r.stderr)
        die(f"{exe.name} failed (exit {r.returncode})")
    kv = parse_kv(r.stdout)
    err = check(pin, kv, urdf, tip)

    suffix = "_ns" if args.stat == "median" else "_min_ns"
    ns = {k: float(kv[k + suffix]) for k in
          ("rnea_derivatives", "crba", "minverse", "coriolis", "sequence")}
    total = ns["rnea_derivatives"] + ns["minverse"] + ns["coriolis"]
    out = {
        "pinocchio_version": kv["pinocchio_version"],
        "pinocchio_algorithms": kv["algorithms"],
        "pinocchio_eigen_simd": kv["eigen_simd"],
        "pinocchio_flags": " ".join(flags),
        "pinocchio_stat": f"{args.stat} of {kv['repeats']} batches of {kv['calls_per_batch']} calls",
        f"pinocchio_nv_{robot}": kv["nv"],
        f"pinocchio_locked_{robot}": kv["locked"] or "-",
        f"pinocchio_check_max_abs_err_{robot}": f"{err:.3g}",
        f"pinocchio_rnea_derivatives_ns_{robot}": f"{ns['rnea_derivatives']:.1f}",
        f"pinocchio_crba_ns_{robot}": f"{ns['crba']:.1f}",
        f"pinocchio_minverse_ns_{robot}": f"{ns['minverse']:.1f}",
        f"pinocchio_coriolis_ns_{robot}": f"{ns['coriolis']:.1f}",
        f"pinocchio_sum_ns_{robot}": f"{total:.1f}",
        f"pinocchio_sum_with_crba_ns_{robot}": f"{total + ns['crba']:.1f}",
        f"pinocchio_sequence_ns_{robot}": f"{ns['sequence']:.1f}",
    }
    for k, v in out.items():
        print(f"{k}={v}")
    sys.stdout.flush()

    if binary is not None:
        theirs = run_bench(binary)
        ratio(theirs, robot, total, "")

    if args.native:
        native = build_native()
        theirs = run_bench(native, prefix="native_")
        ratio(theirs, robot, total, "native_")


def run_bench(binary, prefix=""):
    """`binary bench --kv`: prints its lines that mention panda or ur5 (keys with `prefix`)."""
    t = subprocess.run([str(binary), "bench", "--kv"], capture_output=True, text=True, cwd=ROOT)
    if t.returncode != 0:
        sys.stderr.write(t.stdout + t.stderr)
        die(f"`{binary} bench --kv` failed (exit {t.returncode})")
    theirs = {}
    for line in t.stdout.splitlines():
        if "panda" in line or "ur5" in line:
            k, sep, v = line.partition("=")
            if sep:
                print(f"{prefix}{k.strip()}={v.strip()}")
                theirs[k.strip()] = v.strip()
    sys.stdout.flush()
    return theirs


def ratio(theirs, robot, total, prefix):
    key = f"gains_generated_ns_{robot}"
    if key in theirs:
        try:
            r = float(theirs[key]) / total
            print(f"ratio_{prefix}generated_to_pinocchio_{robot}={r:.3f}")
        except ValueError:
            print(f"# {key}={theirs[key]!r} is not a number: no ratio", file=sys.stderr)


def build_native():
    """tvsmc built as Pinocchio is, for this machine's CPU: `cargo build --release --features
    shipped-robots` with
    RUSTFLAGS="-C target-cpu=native" into target/pinocchio-bench/tvsmc-native (cargo rebuilds
    what changed)."""
    target = BUILD / "tvsmc-native"
    env = dict(os.environ, RUSTFLAGS="-C target-cpu=native", CARGO_TARGET_DIR=str(target))
    print("# cargo build --release --features shipped-robots --bin tvsmc with "
          "RUSTFLAGS='-C target-cpu=native' "
          f"into {target.relative_to(ROOT)} (the first build takes a few minutes) ...",
          file=sys.stderr)
    r = subprocess.run(["cargo", "build", "--release", "--features", "shipped-robots",
                        "--bin", "tvsmc"], cwd=ROOT, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stderr[-20000:])
        die(f"cargo build (native) failed (exit {r.returncode})")
    return target / "release" / "tvsmc"


if __name__ == "__main__":
    main()
