# Panda's generated controller from C and C++ (docs/c.md). `make` generates Panda's crate twice
# with the CLI (f64, and f32 for the firmware loop), builds each with cargo, links the static
# libraries into the programs below and runs them: exit 0 when every one agrees with the ticks
# `tvsmc serve` recorded (the crate's tests/c/ticks.h). tests/examples_c.rs runs it.
#   make                   panda (C), panda_cpp (C++ wrapper), firmware_loop (f32, no std), size
#   make bench             bench_step (C, f64 and f32), bench_canary (the control: fixed
#                          arithmetic, timed the same way) and bench_step_rs (the Rust call)
#   make TVSMC=… BUILD=…   another CLI (default: the repository's release build), build directory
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

.PHONY: all check size bench clean FORCE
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

clean:
	rm -rf $(BUILD)
