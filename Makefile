# lutra: GNU make, out-of-tree into $(BUILD).
#
# Source conventions (new files need no Makefile edit):
#   <core dir>/*.c         core library (platform fixedpoint shading tables raster): libc + libm only
#   <core dir>/*.simd.c    compiled once per SIMD backend with that backend's -m flags and
#                          -DLT_SIMD_BACKEND=<name>; symbols are suffixed via LT_SIMD_FN()
#   <core dir>/*.nofp.c    compiled with -mgeneral-regs-only where the compiler supports it, so any
#                          floating-point code there fails the build
#   io/*.c                 host library (OpenEXR, stb)
#   cli/*.c                the lutra command
#   tests/core/test_*.c    cmocka suites that link only the core (cross-tested under qemu)
#   tests/host/test_*.c    cmocka suites that also link io/ and cli/ pieces

BUILD   ?= build
CC      ?= cc
SIMD    ?= auto
OPT     ?= -O2
WERROR  ?= 0
RUN     ?=
SAN     ?=

MACHINE := $(shell $(CC) -dumpmachine 2>/dev/null)
ifneq ($(findstring x86_64,$(MACHINE)),)
  ARCH := x86_64
else ifneq ($(findstring aarch64,$(MACHINE)),)
  ARCH := aarch64
else ifneq ($(findstring arm,$(MACHINE)),)
  ARCH := armv7
else ifneq ($(filter i386% i486% i586% i686%,$(MACHINE)),)
  ARCH := i386
else
  ARCH := generic
endif

# Per-architecture baseline and the SIMD backends built for it.
ARCH_FLAGS_x86_64  :=
ARCH_FLAGS_i386    := -msse2 -mfpmath=sse
ARCH_FLAGS_aarch64 := -mcpu=cortex-a53
ARCH_FLAGS_armv7   := -mcpu=cortex-a7 -mfpu=neon-vfpv4 -mfloat-abi=hard
BACKENDS_x86_64    := scalar sse2 avx2
BACKENDS_i386      := scalar sse2
BACKENDS_aarch64   := scalar neon
BACKENDS_armv7     := scalar neon
BACKENDS_generic   := scalar
NOFP_x86_64        := -mgeneral-regs-only
NOFP_aarch64       := -mgeneral-regs-only

ifeq ($(SIMD),scalar)
  BACKENDS := scalar
else
  BACKENDS := $(BACKENDS_$(ARCH))
endif

BFLAGS_scalar := -fno-tree-vectorize -fno-tree-slp-vectorize
BFLAGS_sse2   := -msse2
BFLAGS_avx2   := -mavx2 -mfma
BFLAGS_neon   :=

VERSION := $(shell cat VERSION 2>/dev/null || echo 0.0.0)
GITREV  := $(shell git rev-parse --short HEAD 2>/dev/null || echo unknown)
# The units that print the revision rebuild when it changes (the stamp is rewritten only then),
# so a binary never reports the commit of an older build.
GITREV_STAMP := $(BUILD)/gitrev.stamp
$(shell mkdir -p $(BUILD) && [ "$$(cat $(GITREV_STAMP) 2>/dev/null)" = "$(GITREV)" ] || echo "$(GITREV)" > $(GITREV_STAMP))
GITREV_USERS := $(shell grep -l LT_GITREV $(wildcard cli/*.c io/*.c tests/host/*.c) 2>/dev/null)

WARN := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla
ifeq ($(WERROR),1)
  WARN += -Werror
endif
# -Wconversion where integer narrowing bugs matter most: platform, fixed point and raster.
WCONV_DIRS := platform fixedpoint raster

BACKEND_DEFS := $(foreach b,$(BACKENDS),-DLT_HAVE_$(shell echo $(b) | tr a-z A-Z)=1)
CPPFLAGS_ALL := -I. -D_POSIX_C_SOURCE=200809L -DLT_VERSION=\"$(VERSION)\" -DLT_GITREV=\"$(GITREV)\" \
                -DLT_ARCH=\"$(ARCH)\" $(BACKEND_DEFS)
CFLAGS_ALL   := -std=c11 $(OPT) -g -ffp-contract=off -fno-strict-aliasing $(WARN) \
                $(ARCH_FLAGS_$(ARCH)) $(SAN) $(EXTRA_CFLAGS)
LDFLAGS_ALL  := $(SAN) $(EXTRA_LDFLAGS)

CORE_DIRS := platform fixedpoint shading tables raster render
CORE_ALL  := $(foreach d,$(CORE_DIRS),$(wildcard $(d)/*.c))
CORE_SIMD := $(filter %.simd.c,$(CORE_ALL))
CORE_NOFP := $(filter %.nofp.c,$(CORE_ALL))
CORE_PLAIN:= $(filter-out %.simd.c %.nofp.c,$(CORE_ALL))

CORE_OBJS := $(CORE_PLAIN:%.c=$(BUILD)/obj/%.o) \
             $(CORE_NOFP:%.c=$(BUILD)/obj/%.o) \
             $(foreach b,$(BACKENDS),$(CORE_SIMD:%.simd.c=$(BUILD)/obj/%.$(b).o))
LIBCORE   := $(BUILD)/liblutra.a

# Host libraries (only for the io/ and cli/ layers and host tests).
PKGS        := OpenEXR zlib
PKG_CFLAGS   = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS     = $(shell pkg-config --libs $(PKGS) 2>/dev/null)
HOST_LIBS    = $(PKG_LIBS) -lstdc++ -lpthread -lm

IO_SRCS   := $(wildcard io/*.c)
IO_OBJS   := $(IO_SRCS:%.c=$(BUILD)/obj/%.o)
LIBIO     := $(BUILD)/liblutra_io.a
CLI_SRCS  := $(wildcard cli/*.c)
CLI_OBJS  := $(CLI_SRCS:%.c=$(BUILD)/obj/%.o)
CLI_LIB   := $(BUILD)/liblutra_cli.a
LUTRA     := $(BUILD)/lutra

CORE_TESTS := $(patsubst tests/core/%.c,$(BUILD)/tests/%,$(wildcard tests/core/test_*.c))
HOST_TESTS := $(patsubst tests/host/%.c,$(BUILD)/tests/%,$(wildcard tests/host/test_*.c))
TEST_SUPPORT := $(wildcard tests/support/*.c)
TEST_SUPPORT_OBJS := $(TEST_SUPPORT:%.c=$(BUILD)/obj/%.o)
SHARED_DATA ?= $(abspath $(CURDIR)/../shared/data)
TEST_CPPFLAGS := -DLT_TEST_DATA=\"$(SHARED_DATA)\" -DLT_SOURCE_DIR=\"$(CURDIR)\"

.PHONY: firmware-test all lib deps test core-test host-test demo bench bench-insn bench-qemu-insn cross-test sanitize fuzz clean layers \
        check-layers

all: $(LIBCORE) $(LUTRA)
lib: $(LIBCORE)

deps:
	@sh scripts/deps.sh host

# the bare-metal Cortex-M build, run under qemu and compared with the host (firmware/README.md)
firmware-test: $(LIBCORE) $(LUTRA)
	@LUTRA=$(LUTRA) BUILD=$(BUILD) CC=$(CC) sh firmware/test.sh

# ---- compile rules ----
wconv = $(if $(filter $(WCONV_DIRS),$(firstword $(subst /, ,$(1)))),-Wconversion,)

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_ALL) $(CFLAGS_ALL) $(call wconv,$<) -MMD -MP -c $< -o $@

$(GITREV_USERS:%.c=$(BUILD)/obj/%.o): $(GITREV_STAMP)

$(BUILD)/obj/%.nofp.o: %.nofp.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_ALL) $(CFLAGS_ALL) $(call wconv,$<) $(NOFP_$(ARCH)) -MMD -MP -c $< -o $@

define simd_rule
$(BUILD)/obj/%.$(1).o: %.simd.c
	@mkdir -p $$(dir $$@)
	$$(CC) $$(CPPFLAGS_ALL) $$(CFLAGS_ALL) $$(call wconv,$$<) $$(BFLAGS_$(1)) -DLT_SIMD_BACKEND=$(1) \
	  -DLT_SIMD_BACKEND_$(shell echo $(1) | tr a-z A-Z)=1 -MMD -MP -c $$< -o $$@
endef
$(foreach b,$(BACKENDS),$(eval $(call simd_rule,$(b))))

$(IO_OBJS) $(CLI_OBJS): CPPFLAGS_ALL += $(PKG_CFLAGS)

$(LIBCORE): $(CORE_OBJS)
	@mkdir -p $(dir $@)
	rm -f $@ && $(AR) rcs $@ $^

$(LIBIO): $(IO_OBJS)
	@mkdir -p $(dir $@)
	rm -f $@ && $(AR) rcs $@ $^

$(CLI_LIB): $(filter-out $(BUILD)/obj/cli/main.o,$(CLI_OBJS))
	@mkdir -p $(dir $@)
	rm -f $@ && $(AR) rcs $@ $^

$(LUTRA): $(BUILD)/obj/cli/main.o $(CLI_LIB) $(LIBIO) $(LIBCORE)
	$(CC) $(LDFLAGS_ALL) -o $@ $^ $(HOST_LIBS)

# ---- tests ----
$(BUILD)/obj/tests/%.o: tests/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_ALL) $(TEST_CPPFLAGS) $(CFLAGS_ALL) -Wno-missing-prototypes -MMD -MP -c $< -o $@

$(BUILD)/obj/tests/host/%.o $(TEST_SUPPORT_OBJS): CPPFLAGS_ALL += $(PKG_CFLAGS)

$(BUILD)/tests/%: $(BUILD)/obj/tests/core/%.o $(LIBCORE)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS_ALL) -o $@ $< $(LIBCORE) -lcmocka -lpthread -lm

$(HOST_TESTS): $(BUILD)/tests/%: $(BUILD)/obj/tests/host/%.o $(TEST_SUPPORT_OBJS) $(CLI_LIB) $(LIBIO) $(LIBCORE)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS_ALL) -o $@ $^ -lcmocka $(HOST_LIBS)

# Core-only test run: this is what cross-test runs under qemu.
core-test: $(CORE_TESTS)
	@sh tests/run.sh "$(RUN)" $(CORE_TESTS)

# The build under `make test` uses every core unless make was given -j (then its jobserver decides).
JOBS ?= $(shell nproc 2>/dev/null || echo 1)
PAR   = $(if $(findstring -j,$(MAKEFLAGS)),,-j$(JOBS))

test: deps
	@$(MAKE) --no-print-directory $(PAR) $(LUTRA) $(CORE_TESTS) $(HOST_TESTS)
	@LUTRA=$(abspath $(LUTRA)) sh tests/run.sh "$(RUN)" $(CORE_TESTS) $(HOST_TESTS) tests/cli/test_*.sh

host-test: $(LUTRA) $(HOST_TESTS)
	@LUTRA=$(abspath $(LUTRA)) sh tests/run.sh "" $(HOST_TESTS) tests/cli/test_*.sh

check-layers layers:
	@sh scripts/check_layers.sh

# ---- the main job ----
demo: deps
	@$(MAKE) --no-print-directory $(PAR) $(LUTRA)
	$(LUTRA) render

bench: $(LUTRA)
	$(LUTRA) bench

bench-insn:
	@sh bench/insn.sh

# the same per-pixel shading counts on armv7 (and TARGETS="armv7 aarch64") under qemu-user
bench-qemu-insn:
	@sh bench/qemu-insn.sh

# ---- cross builds under qemu-user ----
cross-test:
	@sh scripts/deps.sh cross
	@sh scripts/cross-test.sh

# ---- fuzzing (tests/fuzz/README.md): every libFuzzer target for FUZZ_SECONDS each ----
FUZZ_SECONDS ?= 25
fuzz:
	@sh scripts/deps.sh fuzz
	@FUZZ_SECONDS=$(FUZZ_SECONDS) sh tests/fuzz/run.sh

# ---- sanitizers ----
sanitize: deps
	@sh scripts/sanitize.sh

clean:
	rm -rf $(BUILD)

# Keep intermediate objects, so test binaries do not force recompiles.
.SECONDARY:

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
