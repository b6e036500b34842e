# Build with GNU make: static library, the `reschunk` program and the test binary.
# The CMake build (CMakeLists.txt) builds the same three things from the same file lists.
#
#   make              library + build/reschunk
#   make test         everything above + build/reschunk_tests, then runs the whole suite
#   make demo         build, then the main job: the shipped CMU model (docs/models/cmu.rcb) predicts
#                     the held-out second of the shipped clip (docs/examples/cmu_walking.txt), prints
#                     its mpjpe and writes build/demo/cmu_walking.svg (no data folder needed)
#   make demo-train   build, then train a small model on built-in synthetic motion (reschunk demo)
#   NATIVE=0          portable build (no -march=native)
#   WERROR=1          warnings are errors (CI)
#   DEBUG=1           -O0 -g with sanitizers
#   make cross-test ARCH=aarch64|armhf|s390x
#                     cross-build library, program and tests with Debian's cross compilers into
#                     build-ARCH/ and run the whole suite under qemu-user (docs/cross_build.md);
#                     cross-build / cross-run do the two halves, cross-tools installs the tools
#   make npz-check    numpy reads the .npz that export / crosscheck write, equal to their tns
#                     (data_tools/check_npz.py; needs python3-numpy, not part of make test)
#   make firmware ARCH=cortex-m4|cortex-m7|cortex-m55|cortex-a53
#                     the inference core alone, bare-metal, into build-ARCH/libreschunk_infer.a
#   make firmware-test
#                     firmware images for the four QEMU boards, each predicting embedded blobs and
#                     comparing every output bit with the host's prediction (docs/inference.md)
#   make viewer-check the animated HTML figure in headless Chromium: screenshots of two frames differ
#                     where the skeletons are, no console error (data_tools/check_viewer.sh;
#                     installs chromium and netpbm when missing; not part of make test)
#   make fuzz         libFuzzer harnesses (clang, ASan + UBSan) in build/fuzz/ (docs/fuzzing.md)
#   make fuzz-smoke   each harness FUZZ_SECONDS (default 30) from its corpus in fuzz/corpus/
BUILD   ?= build
NATIVE  ?= 1
WERROR  ?= 0
DEBUG   ?= 0
CXX     ?= g++
CC      ?= gcc
AR      ?= ar
ARCH    ?=

# Bare-metal targets of the inference core (docs/inference.md, "Porting"): the core's library only.
FW_ARCHS := cortex-m4 cortex-m7 cortex-m55 cortex-a53
ifneq ($(filter $(ARCH),$(FW_ARCHS)),)
  FIRMWARE := $(ARCH)
  override ARCH :=
  BUILD  := build-$(FIRMWARE)
  NATIVE := 0
  FW_TRIPLE := $(if $(filter cortex-a53,$(FIRMWARE)),aarch64-linux-gnu,arm-none-eabi)
  # The target's toolchain even where the host's compiler was named on the command line.
  override CXX := $(FW_TRIPLE)-g++
  override CC  := $(FW_TRIPLE)-gcc
  override AR  := $(FW_TRIPLE)-ar
  # The target's flags: a firmware links the archive when built with the same ones. The C library:
  # newlib on Cortex-M, picolibc on the A53 (docs/inference.md, "Porting").
  FW_FLAGS_cortex-m4  := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
  FW_FLAGS_cortex-m7  := -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard
  FW_FLAGS_cortex-m55 := -mcpu=cortex-m55 -mthumb -mfloat-abi=hard
  # -mstrict-align: with the MMU off all memory is Device memory, where unaligned accesses fault.
  # -fno-tree-dse: GCC 12's dead-store elimination shortens a struct's zeroing to a start that is
  # only 8-byte aligned, which its block clear then writes with 16-byte stores even under
  # -mstrict-align (GCC bug 103100): an alignment fault with the MMU off (docs/inference.md).
  FW_FLAGS_cortex-a53 := -mcpu=cortex-a53 -ffreestanding -mstrict-align -fno-tree-dse
  FW_FLAGS := $(FW_FLAGS_$(FIRMWARE)) -ffunction-sections -fdata-sections
  # Debian's aarch64 C++ compiler is the Linux one: the core compiles against its headers (it uses
  # only the header-only part of libstdc++ and memcpy, memset and sqrt, the same ABI in picolibc),
  # and the firmware links picolibc.
  ARCH_FLAGS := $(FW_FLAGS)
endif

# Cross builds: every tool comes from the target's toolchain (never the host's ar or g++).
ifneq ($(ARCH),)
  CROSS_aarch64 := aarch64-linux-gnu
  CROSS_armhf   := arm-linux-gnueabihf
  CROSS_s390x   := s390x-linux-gnu
  TRIPLE := $(CROSS_$(ARCH))
  ifeq ($(TRIPLE),)
    $(error ARCH must be aarch64, armhf or s390x, got '$(ARCH)')
  endif
  QEMU_aarch64 := qemu-aarch64
  QEMU_armhf   := qemu-arm
  QEMU_s390x   := qemu-s390x
  QEMU  := $(QEMU_$(ARCH)) -L /usr/$(TRIPLE)
  CXX   := $(TRIPLE)-g++
  CC    := $(TRIPLE)-gcc
  AR    := $(TRIPLE)-ar
  BUILD := build-$(ARCH)
  NATIVE := 0
  # armhf: Debian's baseline is ARMv7 + VFPv3-D16; NEON (-mfpu=neon) is what the GEMM kernel
  # vectorises for. ARM_FPU= (empty) builds for the plain baseline.
  ARM_FPU ?= neon
  ifeq ($(ARCH),armhf)
    ifneq ($(ARM_FPU),)
      ARCH_FLAGS := -mfpu=$(ARM_FPU)
    endif
  endif
  # Tests only drive the library: -O1 compiles them much faster; the library keeps -O3.
  TEST_OPT := -O1
endif

# Build in parallel on all cores unless the caller chose -j.
ifeq (,$(filter -j%,$(MAKEFLAGS)))
  MAKEFLAGS += -j$(shell nproc 2>/dev/null || echo 2)
endif

WARN     := -Wall -Wextra -Wpedantic
CXXFLAGS := -std=c++20 $(WARN) -Isrc -ffp-contract=off -fno-math-errno -MMD -MP
ifeq ($(DEBUG),1)
  CXXFLAGS += -O0 -g -fsanitize=address,undefined
  LDFLAGS  += -fsanitize=address,undefined
else
  CXXFLAGS += -O3
endif
CXXFLAGS += $(ARCH_FLAGS)
ifeq ($(NATIVE),1)
  CXXFLAGS += -march=native
  # Some AVX-512 targets (e.g. -march=rocketlake) default to 256-bit vectors; the GEMM kernel's
  # 9x32 register block then spills. Ask for 512-bit vectors in that one file.
  ifneq ($(shell $(CXX) -march=native -dM -E -x c++ /dev/null 2>/dev/null | grep -c __AVX512F__),0)
    KERNEL_FLAGS := -mprefer-vector-width=512
  endif
endif
ifeq ($(WERROR),1)
  CXXFLAGS += -Werror
endif

LDLIBS += -pthread

# The GEMM micro-kernel, which gets KERNEL_FLAGS (its fused multiply-adds are explicit, and every
# file is built with -ffp-contract=off: docs/numerics.md).
KERNEL_SOURCES := src/kernels/gemm_micro.cpp

LIB_SOURCES  := $(sort $(shell find src -name '*.cpp' ! -path 'src/app/*' ! -path 'src/infer/*'))
# The inference core (src/infer, docs/inference.md): no exceptions, no RTTI, no C++ runtime;
# libreschunk_infer.a links into a C program with -lm alone.
# It calls the kernel layer's forwards; the kernel files it needs are compiled a second time
# with the core's restrictions into obj-infer/ and archived with it.
INFER_SOURCES := $(sort $(shell find src/infer -name '*.cpp'))
INFER_KERNELS := $(addprefix src/kernels/,activations.cpp batch_norm.cpp gc_layer.cpp gemm.cpp gemm_micro.cpp \
                   graph_conv.cpp pono.cpp reduce.cpp residual_chunks.cpp)
INFER_FLAGS   := -fno-exceptions -fno-rtti
ifneq ($(FIRMWARE),)
  # Nothing of the C++ runtime: no guard variables, no unwind tables.
  INFER_FLAGS += -fno-threadsafe-statics -fno-asynchronous-unwind-tables -fno-unwind-tables
endif
APP_SOURCES  := $(sort $(shell find src/app -name '*.cpp'))
TEST_SOURCES := $(sort $(shell find tests -name '*.cpp'))

LIB_OBJECTS  := $(LIB_SOURCES:%.cpp=$(BUILD)/obj/%.o)
INFER_OBJECTS := $(INFER_SOURCES:%.cpp=$(BUILD)/obj/%.o) $(INFER_KERNELS:%.cpp=$(BUILD)/obj-infer/%.o)
APP_OBJECTS  := $(APP_SOURCES:%.cpp=$(BUILD)/obj/%.o)
TEST_OBJECTS := $(TEST_SOURCES:%.cpp=$(BUILD)/obj/%.o)

LIB   := $(BUILD)/libreschunk.a
INFER_LIB := $(BUILD)/libreschunk_infer.a
INFER_EXAMPLE := $(BUILD)/infer_example
APP   := $(BUILD)/reschunk
TESTS := $(BUILD)/reschunk_tests

GTEST_LIBS := -lgtest -lgtest_main
ifeq ($(ARCH),)
  # Native tests: GoogleTest from Debian's libgtest-dev, installed when missing (as root), so
  # that `make test` alone sets up a fresh machine.
  GTEST_TOOLS := gtest-tools
endif
ifneq ($(ARCH),)
  # GoogleTest from its Debian source package, compiled by the same cross compiler.
  GTEST_SRC     := /usr/src/googletest/googletest
  GTEST_INCLUDE := -isystem $(GTEST_SRC)/include
  GTEST_LIB     := $(BUILD)/gtest/libgtest.a
  GTEST_LIBS    := $(GTEST_LIB)
endif

.PHONY: all test demo demo-train npz-check viewer-check clean bench infer-cost cross-test cross-build cross-run cross-tools fuzz fuzz-tools fuzz-smoke \
        firmware firmware-tools firmware-test gtest-tools
all: $(APP) $(INFER_LIB)

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) $(if $(filter $<,$(KERNEL_SOURCES)),$(KERNEL_FLAGS),) -c $< -o $@

$(BUILD)/obj/src/infer/%.o: CXXFLAGS += $(INFER_FLAGS)

$(BUILD)/obj-infer/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) $(INFER_FLAGS) $(if $(filter $<,$(KERNEL_SOURCES)),$(KERNEL_FLAGS),) -c $< -o $@

$(BUILD)/obj/tests/%.o: CXXFLAGS += -Itests $(GTEST_INCLUDE) $(TEST_OPT)

$(LIB): $(LIB_OBJECTS)
	@mkdir -p $(dir $@)
	rm -f $@ && $(AR) rcs $@ $^

$(INFER_LIB): $(INFER_OBJECTS)
	@mkdir -p $(dir $@)
	rm -f $@ && $(AR) rcs $@ $^

# The documented C example: C99, the header only, linked with the C driver and -lm alone
# (plus the sanitizer runtimes the library was built with under DEBUG=1: $(LDFLAGS)).
$(INFER_EXAMPLE): docs/examples/infer_example.c src/infer/reschunk_infer.h $(INFER_LIB)
	$(CC) -std=c99 -Wall -Wextra -Wpedantic $(if $(filter 1,$(WERROR)),-Werror,) -O2 $(ARCH_FLAGS) -Isrc/infer \
	  docs/examples/infer_example.c $(INFER_LIB) $(LDFLAGS) -lm -o $@

# Instructions of one call of each C API entry point (rc_predict, rc_model_init,
# rc_model_predict) at batch 1 on MODEL (default: the paper CMU model), counted by callgrind.
# Needs valgrind, so it is not part of `make test` (docs/inference.md quotes its figures).
INFER_COST := $(BUILD)/infer_cost
$(INFER_COST): docs/examples/infer_cost.c src/infer/reschunk_infer.h $(INFER_LIB)
	$(CC) -std=c99 -Wall -Wextra -Wpedantic -O2 $(ARCH_FLAGS) -Isrc/infer docs/examples/infer_cost.c $(INFER_LIB) \
	  $(LDFLAGS) -lm -o $@
infer-cost: $(INFER_COST)
	valgrind --tool=callgrind --callgrind-out-file=$(BUILD)/infer_cost.callgrind $(INFER_COST) $(or $(MODEL),docs/models/cmu.rcb)
	callgrind_annotate --inclusive=yes --threshold=100 $(BUILD)/infer_cost.callgrind | grep -E '(rc_predict|rc_model_init|rc_model_predict) '

$(APP): $(APP_OBJECTS) $(LIB) $(INFER_LIB)
	$(CXX) $(CXXFLAGS) $(LDFLAGS) $^ -o $@ $(LDLIBS)

$(TEST_OBJECTS): | $(GTEST_TOOLS)
gtest-tools:
	@[ -f /usr/include/gtest/gtest.h ] || { [ "$$(id -u)" = 0 ] && apt-get update && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends libgtest-dev; } || \
	  { echo "make test needs GoogleTest: apt-get install libgtest-dev (as root)" >&2; exit 2; }

$(TESTS): $(TEST_OBJECTS) $(LIB) $(INFER_LIB) $(GTEST_LIB)
	$(CXX) $(CXXFLAGS) $(LDFLAGS) $(TEST_OBJECTS) $(LIB) $(INFER_LIB) -o $@ $(GTEST_LIBS) $(LDLIBS)

$(BUILD)/gtest/libgtest.a:
	@mkdir -p $(dir $@)
	$(CXX) -std=c++20 -O1 -isystem $(GTEST_SRC)/include -I$(GTEST_SRC) $(ARCH_FLAGS) -c $(GTEST_SRC)/src/gtest-all.cc -o $(BUILD)/gtest/gtest-all.o
	$(CXX) -std=c++20 -O1 -isystem $(GTEST_SRC)/include -I$(GTEST_SRC) $(ARCH_FLAGS) -c $(GTEST_SRC)/src/gtest_main.cc -o $(BUILD)/gtest/gtest_main.o
	rm -f $@ && $(AR) rcs $@ $(BUILD)/gtest/gtest-all.o $(BUILD)/gtest/gtest_main.o

# The whole default suite. Data tests skip (with a message) unless data are unpacked; see README.
test: $(APP) $(TESTS) $(INFER_EXAMPLE)
	cd $(BUILD) && RESCHUNK_BIN=$(abspath $(APP)) RESCHUNK_INFER_EXAMPLE=$(abspath $(INFER_EXAMPLE)) \
	  RESCHUNK_SOURCE=$(CURDIR) ./reschunk_tests

# Cross: the tests run under qemu-user with the target's sysroot; they start the program
# through a wrapper script (the host shell cannot exec a foreign binary without binfmt_misc).
# qemu-user emulates 10-30x slower than native: the few wall-clock bounds of the suite (speed
# guards, not results) are scaled by QEMU_TIME_SCALE (tests/support/paths.hpp).
QEMU_TIME_SCALE ?= 20
ifneq ($(ARCH),)
# cross-build: compile only; cross-run: run the suite on what is built (so .ci/run can build the
# next target while one runs); cross-test: both.
cross-test: cross-build
	$(MAKE) ARCH=$(ARCH) cross-run

cross-build: cross-tools
	$(MAKE) ARCH=$(ARCH) $(APP) $(TESTS) $(INFER_EXAMPLE)

# CROSS_SHARDS=N runs the suite as N GoogleTest shards side by side (one qemu process each; for a
# machine with N idle cores), prints each shard's output when all have ended and fails if any did.
CROSS_SHARDS ?= 1
ifeq ($(shell echo '$(CROSS_SHARDS)' | grep -xE '[1-9][0-9]?'),)
  $(error CROSS_SHARDS must be a whole number from 1 to 99, got '$(CROSS_SHARDS)')
endif
cross-run:
	for p in reschunk infer_example; do \
	  printf '#!/bin/sh\nexec $(QEMU) "$$(dirname "$$0")/%s" "$$@"\n' $$p > $(BUILD)/$$p-qemu && chmod +x $(BUILD)/$$p-qemu; done
	cd $(BUILD) && export RESCHUNK_BIN=$(abspath $(BUILD))/reschunk-qemu \
	  RESCHUNK_INFER_EXAMPLE=$(abspath $(BUILD))/infer_example-qemu RESCHUNK_SOURCE=$(CURDIR) \
	  RESCHUNK_TIME_SCALE=$(QEMU_TIME_SCALE) && \
	if [ "$(CROSS_SHARDS)" -le 1 ]; then exec $(QEMU) ./reschunk_tests; fi; \
	pids=""; i=0; while [ $$i -lt $(CROSS_SHARDS) ]; do \
	  GTEST_TOTAL_SHARDS=$(CROSS_SHARDS) GTEST_SHARD_INDEX=$$i $(QEMU) ./reschunk_tests > shard-$$i.log 2>&1 & \
	  pids="$$pids $$!"; i=$$((i + 1)); done; \
	status=0; i=0; for p in $$pids; do \
	  wait $$p || { status=1; echo "shard $$i of $(CROSS_SHARDS) failed" >&2; }; \
	  echo "== shard $$i of $(CROSS_SHARDS)"; cat shard-$$i.log; i=$$((i + 1)); done; \
	exit $$status

# Installs the cross compiler, qemu-user and the GoogleTest sources when missing (Debian names).
cross-tools:
	@command -v $(CXX) >/dev/null && command -v $(QEMU_$(ARCH)) >/dev/null && [ -f $(GTEST_SRC)/src/gtest-all.cc ] || \
	  (apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
	     g++-$(TRIPLE) qemu-user googletest)
else
cross-test cross-build cross-run cross-tools:
	@echo "usage: make cross-test ARCH=aarch64|armhf|s390x" >&2; exit 2
endif

demo: $(APP)
	@mkdir -p $(BUILD)/demo
	$(APP) predict --checkpoint docs/models/cmu.rcb --input docs/examples/cmu_walking.txt --hold-out \
	  --figure $(BUILD)/demo/cmu_walking.svg --out $(BUILD)/demo/cmu_walking_predicted.txt

demo-train: $(APP)
	$(APP) demo

# The Python with numpy (Debian's python3-numpy), e.g. PYTHON=/usr/bin/python3.
PYTHON ?= python3
npz-check: $(APP)
	$(PYTHON) data_tools/check_npz.py --bin $(APP)

viewer-check: $(APP)
	RESCHUNK_BIN=$(abspath $(APP)) CXX="$(CXX)" sh data_tools/check_viewer.sh $(BUILD)/viewer-check

bench: $(APP)
	$(APP) bench gemm
	$(APP) bench train
	$(APP) bench infer --batch 1

clean:
	rm -rf $(BUILD)

# ---- Fuzzing (docs/fuzzing.md) -------------------------------------------------------------
# The library (+ the flag parser) rebuilt with clang, ASan, UBSan and libFuzzer coverage into
# build/fuzz/, one binary per reader. fuzz-tools installs clang and the libFuzzer runtime from
# Debian when they are missing (fuzz/install_tools.sh).
FUZZ_CXX     ?= clang++
FUZZ_SECONDS ?= 30
FUZZ_BUILD   := $(BUILD)/fuzz
FUZZ_FLAGS   := -std=c++20 -Isrc -Ifuzz -O1 -g -fno-omit-frame-pointer -ffp-contract=off \
                -fsanitize=address,undefined -fno-sanitize-recover=undefined -MMD -MP
FUZZ_TARGETS := $(sort $(patsubst fuzz/fuzz_%.cpp,%,$(wildcard fuzz/fuzz_*.cpp)))
# The library without the layers no reader needs (training loop, evaluation, figures,
# crosscheck), the inference core (fuzz_blob; compiled with exceptions here, which it never
# uses) and the flag parser.
FUZZ_SOURCES := $(filter-out $(addprefix src/,$(addsuffix /%,train eval viz crosscheck)),$(LIB_SOURCES)) \
                $(INFER_SOURCES) src/app/flags.cpp
FUZZ_OBJECTS := $(patsubst %.cpp,$(FUZZ_BUILD)/obj/%.o,$(FUZZ_SOURCES))
FUZZ_BINS    := $(FUZZ_TARGETS:%=$(FUZZ_BUILD)/fuzz_%)

# Objects are kept: make would otherwise delete them as intermediates of the pattern rule below.
.PRECIOUS: $(FUZZ_BUILD)/obj/%.o

$(FUZZ_BUILD)/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_BUILD)/fuzz_%: $(FUZZ_BUILD)/obj/fuzz/fuzz_%.o $(FUZZ_OBJECTS)
	$(FUZZ_CXX) $(FUZZ_FLAGS) -fsanitize=fuzzer $^ -o $@ -pthread

fuzz-tools:
	@FUZZ_CXX=$(FUZZ_CXX) fuzz/install_tools.sh

fuzz: fuzz-tools
	$(MAKE) $(FUZZ_BINS)

fuzz-smoke: fuzz
	fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

include docs/examples/firmware/firmware.mk

-include $(LIB_OBJECTS:.o=.d) $(INFER_OBJECTS:.o=.d) $(APP_OBJECTS:.o=.d) $(TEST_OBJECTS:.o=.d)
-include $(wildcard $(FUZZ_BUILD)/obj/*/*.d $(FUZZ_BUILD)/obj/*/*/*.d)
