# Build with GNU make: static library, the `reschunk` program and the test binary.
# The CMake build (CMakeLists.txt) builds the same three things from the same file lists.
#
#   make              library + build/reschunk
#   make test         everything above + build/reschunk_tests, then runs the whole suite
#   make demo         build, then run the built-in demo job
#   NATIVE=0          portable build (no -march=native)
#   WERROR=1          warnings are errors (CI)
#   DEBUG=1           -O0 -g with sanitizers
#   make fuzz         libFuzzer harnesses (clang, ASan + UBSan) in build/fuzz/ (docs/fuzzing.md)
#   make fuzz-smoke   each harness FUZZ_SECONDS (default 30) from its corpus in fuzz/corpus/
BUILD   ?= build
NATIVE  ?= 1
WERROR  ?= 0
DEBUG   ?= 0
CXX     ?= g++

# Build in parallel on all cores unless the caller chose -j.
ifeq (,$(filter -j%,$(MAKEFLAGS)))
  MAKEFLAGS += -j$(shell nproc 2>/dev/null || echo 2)
endif

WARN     := -Wall -Wextra -Wpedantic
CXXFLAGS := -std=c++20 $(WARN) -Isrc -ffp-contract=off -MMD -MP
ifeq ($(DEBUG),1)
  CXXFLAGS += -O0 -g -fsanitize=address,undefined
  LDFLAGS  += -fsanitize=address,undefined
else
  CXXFLAGS += -O3
endif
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

# Files whose inner loops are allowed to contract a*b+c into FMA (docs/numerics.md).
FMA_SOURCES := src/kernels/gemm_micro.cpp

LIB_SOURCES  := $(sort $(shell find src -name '*.cpp' ! -path 'src/app/*'))
APP_SOURCES  := $(sort $(shell find src/app -name '*.cpp'))
TEST_SOURCES := $(sort $(shell find tests -name '*.cpp'))

LIB_OBJECTS  := $(LIB_SOURCES:%.cpp=$(BUILD)/obj/%.o)
APP_OBJECTS  := $(APP_SOURCES:%.cpp=$(BUILD)/obj/%.o)
TEST_OBJECTS := $(TEST_SOURCES:%.cpp=$(BUILD)/obj/%.o)

LIB   := $(BUILD)/libreschunk.a
APP   := $(BUILD)/reschunk
TESTS := $(BUILD)/reschunk_tests

GTEST_LIBS := -lgtest -lgtest_main

.PHONY: all test demo clean bench fuzz fuzz-tools fuzz-smoke
all: $(APP)

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) $(if $(filter $<,$(FMA_SOURCES)),-ffp-contract=fast $(KERNEL_FLAGS),) -c $< -o $@

$(BUILD)/obj/tests/%.o: CXXFLAGS += -Itests

$(LIB): $(LIB_OBJECTS)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(APP): $(APP_OBJECTS) $(LIB)
	$(CXX) $(CXXFLAGS) $(LDFLAGS) $^ -o $@ $(LDLIBS)

$(TESTS): $(TEST_OBJECTS) $(LIB)
	$(CXX) $(CXXFLAGS) $(LDFLAGS) $^ -o $@ $(GTEST_LIBS) $(LDLIBS)

# The whole default suite. Data tests skip (with a message) unless data are unpacked; see README.
test: $(APP) $(TESTS)
	cd $(BUILD) && RESCHUNK_BIN=$(abspath $(APP)) RESCHUNK_SOURCE=$(CURDIR) ./reschunk_tests

demo: $(APP)
	$(APP) demo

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
# crosscheck), and the flag parser.
FUZZ_SOURCES := $(filter-out $(addprefix src/,$(addsuffix /%,train eval viz crosscheck)),$(LIB_SOURCES)) src/app/flags.cpp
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

-include $(LIB_OBJECTS:.o=.d) $(APP_OBJECTS:.o=.d) $(TEST_OBJECTS:.o=.d)
-include $(wildcard $(FUZZ_BUILD)/obj/*/*.d $(FUZZ_BUILD)/obj/*/*/*.d)
