# Panda's generated controller from C and C++ (docs/c.md). `make` generates Panda's crate twice
# with the CLI (f64, and f32 for the firmware loop), builds each with cargo, links the static
# libraries into the programs below and runs them: exit 0 when every one agrees with the ticks
# `tvsmc serve` recorded (the crate's tests/c/ticks.h). tests/examples_c.rs runs it.
#   make                   panda (C), panda_cpp (C++ wrapper), firmware_loop (f32, no std), size
#   make bench             bench_step (C, f64 and f32), bench_canary (the control: fixed
#                          arithmetic, timed the same way) and bench_step_rs (the Rust call)
#   make TVSMC=… BUILD=…   another CLI (default: the repository's release build), build directory
#   make thumbv7em         firmware_loop on a Cortex-M4F under QEMU (docs/c.md, "Cortex-M4"; not
#                          in CI): THUMB_OPT=2 (gcc -O2, rustc opt-level 3) or s (-Os, "s")
ROOT := $(abspath ../..)
TVSMC ?= $(ROOT)/target/release/tvsmc
CONFIG ?= $(ROOT)/configs/panda-joint-sine.toml
BUILD ?= build
CARGO ?= cargo
CARGO_FLAGS ?=
CC ?= cc
CXX ?= c++
RUSTC ?= rustc
WARN := -Wall -Wextra -Werror -pedantic
CFLAGS ?= -O2
HOST_LIBS := -lm -lpthread -ldl

F64 := $(BUILD)/panda-controller
F32 := $(BUILD)/panda-controller-f32
LIB := libtvsmc_panda_controller
LIB64 := $(F64)/target/release/$(LIB).a
# The f32 library for the firmware: without std, its own panic handler (a loop), panics abort.
LIB32 := $(F32)/target/release/$(LIB).a
INC64 := -I$(F64)/include -I$(F64)/tests/c
INC32 := -I$(F32)/include -I$(F32)/tests/c

.PHONY: all check size bench clean thumbv7em FORCE
all: check size
FORCE:

check: $(BUILD)/panda $(BUILD)/panda_cpp $(BUILD)/firmware_loop
	$(BUILD)/panda
	$(BUILD)/panda_cpp
	$(BUILD)/firmware_loop && echo "firmware_loop: 40 f32 ticks agree"

$(F64)/Cargo.toml: $(CONFIG) $(TVSMC)
	$(TVSMC) generate --config $(CONFIG) --out $(F64)
$(F32)/Cargo.toml: $(CONFIG) $(TVSMC)
	$(TVSMC) generate --config $(CONFIG) --out $(F32) --precision f32

# cargo decides whether the library is up to date.
$(LIB64): $(F64)/Cargo.toml FORCE
	cd $(F64) && $(CARGO) build --release $(CARGO_FLAGS)
$(LIB32): $(F32)/Cargo.toml FORCE
	cd $(F32) && CARGO_PROFILE_RELEASE_PANIC=abort \
	    $(CARGO) build --release $(CARGO_FLAGS) --no-default-features --features panic-handler

$(BUILD)/panda: panda.c $(LIB64)
	$(CC) -std=c11 $(WARN) $(CFLAGS) $(INC64) panda.c $(LIB64) $(HOST_LIBS) -o $@
$(BUILD)/panda_cpp: panda.cpp $(LIB64)
	$(CXX) -std=c++17 $(WARN) $(CFLAGS) $(INC64) panda.cpp $(LIB64) $(HOST_LIBS) -o $@
# The loop's object, then linked with --gc-sections: what the loop reaches of the library (and
# without it the precompiled core of a no-std library asks for rust_eh_personality).
$(BUILD)/firmware_loop.o: firmware_loop.c $(LIB32)
	$(CC) -std=c11 $(WARN) $(CFLAGS) $(INC32) -ffunction-sections -c firmware_loop.c -o $@
$(BUILD)/firmware_loop: $(BUILD)/firmware_loop.o $(LIB32)
	$(CC) -Wl,--gc-sections $(BUILD)/firmware_loop.o $(LIB32) -lm -o $@

# Code size: the loop's object (the ticks' table is its .rodata), and the program.
size: $(BUILD)/firmware_loop
	size $(BUILD)/firmware_loop.o $(BUILD)/firmware_loop

$(BUILD)/bench_step: bench_step.c $(LIB64)
	$(CC) -std=c11 -Wall -Wextra -Werror $(CFLAGS) $(INC64) bench_step.c $(LIB64) $(HOST_LIBS) -o $@
$(BUILD)/bench_step_f32: bench_step.c $(LIB32)
	$(CC) -std=c11 -Wall -Wextra -Werror $(CFLAGS) $(INC32) -DREAL=float -DLABEL='"f32"' \
	    -Wl,--gc-sections bench_step.c $(LIB32) -lm -o $@
# The control: the same timing of a fixed chain of multiply-adds instead of the step.
$(BUILD)/bench_canary: bench_step.c $(LIB64)
	$(CC) -std=c11 -Wall -Wextra -Werror $(CFLAGS) $(INC64) -DCANARY -DLABEL='"canary"' \
	    bench_step.c $(LIB64) $(HOST_LIBS) -o $@
$(BUILD)/bench_step_rs: bench_step.rs $(LIB64)
	$(RUSTC) -O --edition 2021 bench_step.rs -o $@ \
	    --extern tvsmc_panda_controller=$(F64)/target/release/$(LIB).rlib -L $(F64)/target/release/deps
# CPU: the core to pin to; FIFO=fifo runs the C benchmarks SCHED_FIFO (root or CAP_SYS_NICE).
CPU ?= 1
CALLS ?= 1000000
FIFO ?=
bench: $(BUILD)/bench_step $(BUILD)/bench_step_f32 $(BUILD)/bench_canary $(BUILD)/bench_step_rs
	$(BUILD)/bench_step $(CALLS) $(CPU) $(FIFO)
	$(BUILD)/bench_step_f32 $(CALLS) $(CPU) $(FIFO)
	$(BUILD)/bench_canary $(CALLS) $(CPU) $(FIFO)
	taskset -c $(CPU) $(BUILD)/bench_step_rs $(F64)/tests/c/ticks.h $(CALLS)

# --- Cortex-M4F (thumbv7em-none-eabihf) under QEMU's mps2-an386 ---------------------------------
# Needs Debian's rustc-web, cargo-web, rust-web-src (rustc 1.85 and its library's sources, for
# -Z build-std), gcc-arm-none-eabi, libnewlib-arm-none-eabi (libm) and qemu-system-arm. The same
# f32 crate as above, built with core from source; the loop linked -nostdlib with newlib's libm
# and libgcc only (a libc symbol would fail the link; compiler-builtins' fmax and soft-float
# come first, so no member of either is used), started by thumbv7em/startup.c. Then the sizes
# and the static stack by tools/thumbv7em_report.py.
THUMB_OPT ?= 2
THUMB_RUSTC ?= /usr/bin/rustc
THUMB_CARGO ?= /usr/bin/cargo
ARM_PREFIX ?= arm-none-eabi-
QEMU_ARM ?= qemu-system-arm
ARM_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
THUMB := $(BUILD)/thumbv7em-O$(THUMB_OPT)
THUMB_RUST_OPT := $(if $(filter s,$(THUMB_OPT)),s,3)
LIBT := $(THUMB)/target/thumbv7em-none-eabihf/release/$(LIB).a
# RUSTC_BOOTSTRAP=1 for build-std on a stable rustc. The panic messages' paths without BUILD's,
# so that the sizes do not depend on it.
$(LIBT): $(F32)/Cargo.toml FORCE
	cd $(F32) && RUSTC=$(THUMB_RUSTC) RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR=$(abspath $(THUMB))/target \
	    CARGO_PROFILE_RELEASE_PANIC=abort CARGO_PROFILE_RELEASE_OPT_LEVEL=$(THUMB_RUST_OPT) \
	    RUSTFLAGS="-Zemit-stack-sizes --remap-path-prefix=$(abspath $(F32))=panda-controller-f32" \
	    $(THUMB_CARGO) rustc --lib --crate-type staticlib --release \
	    --target thumbv7em-none-eabihf -Zbuild-std=core $(CARGO_FLAGS) \
	    --no-default-features --features panic-handler
ARM_CFLAGS := $(ARM_ARCH) -O$(THUMB_OPT) -ffunction-sections -fdata-sections -fstack-usage
$(THUMB)/firmware_loop.o: firmware_loop.c thumbv7em/stack.h $(LIBT)
	$(ARM_PREFIX)gcc -std=c11 $(WARN) $(ARM_CFLAGS) $(INC32) -Ithumbv7em \
	    -DFIRMWARE_LOOP_HOOKS='"stack.h"' -c firmware_loop.c -o $@
$(THUMB)/startup.o: thumbv7em/startup.c thumbv7em/stack.h $(LIBT)
	$(ARM_PREFIX)gcc -std=gnu11 -Wall -Wextra -Werror $(ARM_CFLAGS) -c $< -o $@
# The same with QEMU's instruction count of tvsmc_panda_step (run with -icount shift=0).
$(THUMB)/startup_count.o: thumbv7em/startup.c thumbv7em/stack.h $(LIBT)
	$(ARM_PREFIX)gcc -std=gnu11 -Wall -Wextra -Werror $(ARM_CFLAGS) $(INC32) -DCOUNT_STEP -c $< -o $@
ARM_LINK = $(ARM_PREFIX)gcc $(ARM_ARCH) -nostdlib -T thumbv7em/mps2-an386.ld -Wl,--gc-sections \
	-Wl,--no-warn-execstack -Wl,-Map=$(@:.elf=.map) $(filter %.o %.a,$^) -lm -lgcc -o $@
$(THUMB)/firmware_loop.elf: $(THUMB)/startup.o $(THUMB)/firmware_loop.o $(LIBT) thumbv7em/mps2-an386.ld
	$(ARM_LINK)
$(THUMB)/firmware_loop_count.elf: $(THUMB)/startup_count.o $(THUMB)/firmware_loop.o $(LIBT) \
	    thumbv7em/mps2-an386.ld
	$(ARM_LINK)
# Semihosting writes to QEMU's stderr; its SYS_EXIT_EXTENDED status is QEMU's.
QEMU_RUN := $(QEMU_ARM) -M mps2-an386 -nographic -monitor none -serial none -semihosting
thumbv7em: $(THUMB)/firmware_loop.elf $(THUMB)/firmware_loop_count.elf
	$(QEMU_RUN) -kernel $< && echo "firmware_loop (thumbv7em, QEMU mps2-an386): 40 f32 ticks agree"
	$(QEMU_RUN) -icount shift=0 -kernel $(THUMB)/firmware_loop_count.elf 2>$(THUMB)/count.txt; \
	    s=$$?; grep QEMU $(THUMB)/count.txt; exit $$s
	$(ARM_PREFIX)size $(THUMB)/firmware_loop.o $<
	@m=$$(grep -oE '/lib(c|m|gcc)\.a\([^)]*\)' $(THUMB)/firmware_loop.map | sort -u | sed 's|.*/||'); \
	    echo "newlib's libc and libm, libgcc: members linked: $${m:-none}"
	python3 $(ROOT)/tools/thumbv7em_report.py $(THUMB)

clean:
	rm -rf $(BUILD)
