# swimctl build. `make` builds bin; `make test` installs what is missing,
# builds and runs every test (plain and under ASan+UBSan); `make demo` runs
# the default scenario. Objects go under build/<variant>/.

CC      ?= cc
STD     := -std=c11 -D_DEFAULT_SOURCE
WARN    := -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes
OPT     ?= -O2 -g
OMP     := -fopenmp
DEB_PKGS := pkg-config libinih-dev libcmocka-dev libnlopt-dev libcjson-dev libgsl-dev clang \
            libclang-rt-14-dev libomp-dev valgrind \
            gcc-avr avr-libc binutils-avr simavr libsimavr-dev libelf-dev libserialport-dev parallel \
            help2man libpng-dev librsvg2-bin
# only for `make firmware`: the Cortex-M4 build
FW_PKGS  := gcc-arm-none-eabi libnewlib-arm-none-eabi

# Evaluated when a recipe runs, i.e. after build/deps.stamp has installed
# the packages pkg-config asks about.
DEP_CFLAGS = $(shell pkg-config --cflags inih nlopt libcjson gsl simavr libelf libserialport 2>/dev/null)
DEP_LIBS   = $(shell pkg-config --libs inih nlopt libcjson gsl simavr libelf libserialport 2>/dev/null) -lm
TEST_CFLAGS = $(shell pkg-config --cflags cmocka 2>/dev/null)
TEST_LIBS   = $(shell pkg-config --libs cmocka 2>/dev/null)

# The layers, enforced: each folder sees only the headers it may include
# (README "Layout"). internal/ folders are private to their layer.
INC_base     := -Ibase -Ibuild
INC_format   := -Ibase -Iformat
INC_model    := -Ibase -Iformat -Imodel -Imodel/internal
INC_planner  := -Ibase -Iformat -Iplanner -Iplanner/internal
INC_ctrl     := -Ibase -Iformat -Imodel -Ictrl -Ictrl/internal -Ifirmware
INC_io       := -Ibase -Iformat -Imodel -Ictrl -Ifit -Iio -Ifirmware
INC_fit      := -Ibase -Iformat -Imodel -Ifit -Ifit/internal
INC_firmware := -Ifirmware
INC_host     := -Ibase -Iformat -Imodel -Ictrl -Ihost -Ifirmware
INC_sitl     := -Ibase -Iformat -Imodel -Ictrl -Ihost -Isitl -Isitl/internal -Ifirmware
INC_drive    := -Ibase -Iformat -Imodel -Ictrl -Ihost -Idrive -Idrive/internal -Ifirmware
INC_run      := -Ibase -Iformat -Imodel -Ictrl -Ihost -Iplanner -Ifit -Iio -Isitl -Idrive -Irun -Irun/internal -Ifirmware
INC_ALL      := -Ibase -Iformat -Imodel -Ictrl -Ihost -Iplanner -Ifit -Iio -Isitl -Idrive -Irun -Icli -Ifirmware
INC_cli      := $(INC_ALL)
INC_tests    := $(INC_ALL) -Imodel/internal -Ictrl/internal -Iplanner/internal -Ifit/internal \
                -Irun/internal
INC_bench    := $(INC_ALL) -Ibench -Ifit/internal
# the include flags of a source file, by its top folder
includes = $(INC_$(firstword $(subst /, ,$(1))))
# a folder's include path, for tests/layers.sh (the folders it may use)
include-path-%:
	@echo $(INC_$*)

BASE_SRC  := $(wildcard base/*.c)
FORMAT_SRC := $(wildcard format/*.c)
MODEL_SRC := $(wildcard model/*.c)
IO_SRC    := $(wildcard io/*.c)
CLI_SRC   := $(wildcard cli/*.c)
SITL_SRC  := $(wildcard sitl/*.c)
DRIVE_SRC := $(wildcard drive/*.c)
RUN_SRC   := $(wildcard run/*.c)
FIT_SRC   := $(wildcard fit/*.c)
TEST_SRC  := $(wildcard tests/unit/test_*.c)
TEST_SUPPORT := $(wildcard tests/unit/support_*.c)

# Two variants: the release build and the sanitized build for tests.
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
V_plain := build/plain
V_san   := build/san

objs = $(patsubst %.c,$(1)/%.o,$(2))

# The commit the program says it was built from (swim --version, file
# headers); rewritten only when it changes, so only swim_version.c rebuilds.
GIT_COMMIT := $(shell git rev-parse --short HEAD 2>/dev/null || echo unknown)$(shell \
    git diff --quiet HEAD -- 2>/dev/null || echo -modified)
build/commit.h: FORCE
	@mkdir -p build
	@echo '#define SWIM_GIT_COMMIT "$(GIT_COMMIT)"' >$@.new
	@cmp -s $@.new $@ 2>/dev/null || mv $@.new $@
	@rm -f $@.new
FORCE:
$(foreach v,plain san tsan fuzz,build/$(v)/base/swim_version.o): build/commit.h

.SECONDARY:
.PHONY: FORCE all deps install uninstall hostile-tests test unit-tests tsan-tests cli-tests firmware-tests drive-tests regression-tests regress-update \
        fuzz fuzz-short valgrind firmware demo figures bench compare clean help
.DEFAULT_GOAL := all

all: bin/swim

help:
	@echo "make all               build bin/swim (what make alone does)"
	@echo "make demo              install missing packages, build, swim the square waypoint scenario, build its Uno program for swim tank"
	@echo "make test              install missing packages, build, run every test below"
	@echo "make unit-tests        the CMocka tests, plain and under ASan+UBSan"
	@echo "make tsan-tests        the unit tests and a map identification under ThreadSanitizer"
	@echo "make cli-tests         the command-line contract, against both builds"
	@echo "make hostile-tests     devices, full disks, size limits, signals, forged files (root: more)"
	@echo "make firmware-tests    the firmware on the ATmega328P in simavr"
	@echo "make drive-tests       swim drive against swim tank (a pseudo-terminal, UDP on 127.0.0.1)"
	@echo "make regression-tests  heading error against tests/regression/baseline.csv"
	@echo "make plot-tests        every figure rendered to PNG, its marks counted (rsvg-convert)"
	@echo "make doc-tests         every command of the README and docs/*.md, as written"
	@echo "make regress-update    rewrite that baseline (only in a commit meant to move it)"
	@echo "make fuzz-short        10 s of each libFuzzer harness"
	@echo "make fuzz              FUZZ_TIME s (default 120) of each"
	@echo "make valgrind          the unit tests and every command under memcheck"
	@echo "make firmware          the Arduino Uno program (SCENARIO=path.ini, TICK_HZ=100), kept for its robot in build/firmware/robot-ID/, and the Cortex-M4 objects, with their sizes"
	@echo "make figures           reproduce the paper's figures into out/figures"
	@echo "make bench             benchmarks (figures only, never a pass/fail)"
	@echo "make compare           the scenarios with mpc, pid and open; the courses with mpc (estimator on, off) and pid"
	@echo "make install PREFIX=P  bin/swim and its man page under P (default /usr/local)"
	@echo "make uninstall PREFIX=P  remove them"
	@echo "make deps              install the Debian packages the build needs, if missing"
	@echo "make clean             remove build outputs"

deps: build/deps.stamp
build/deps.stamp: scripts/ensure-deps.sh Makefile
	@mkdir -p build
	@sh scripts/ensure-deps.sh $(DEB_PKGS)
	@touch $@

# ---- objects (make V=1 shows the commands) -------------------------------
Q := $(if $(V),,@)
$(V_plain)/%.o: %.c | build/deps.stamp
	@mkdir -p $(dir $@)
	@$(if $(V),true,echo "  CC      $<")
	$(Q)$(CC) $(STD) $(WARN) $(OPT) $(OMP) $(call includes,$<) $(DEP_CFLAGS) $(TEST_CFLAGS) -MMD -MP -c $< -o $@

$(V_san)/%.o: %.c | build/deps.stamp
	@mkdir -p $(dir $@)
	@$(if $(V),true,echo "  CC san  $<")
	$(Q)$(CC) $(STD) $(WARN) -O1 -g $(OMP) $(SAN_FLAGS) $(call includes,$<) $(DEP_CFLAGS) $(TEST_CFLAGS) -MMD -MP -c $< -o $@

CTRL_SRC  := $(wildcard ctrl/*.c)
HOST_SRC  := $(wildcard host/*.c)
PLANNER_SRC := $(wildcard planner/*.c)
FIRMWARE_SRC := firmware/swim_fw.c firmware/swim_fw_sine.c firmware/swim_link.c
LIB_SRC := $(BASE_SRC) $(FORMAT_SRC) $(MODEL_SRC) $(CTRL_SRC) $(HOST_SRC) $(PLANNER_SRC) $(FIT_SRC) $(FIRMWARE_SRC) $(IO_SRC) $(SITL_SRC) \
           $(DRIVE_SRC) \
           $(RUN_SRC) $(filter-out cli/swim.c,$(CLI_SRC))

$(V_plain)/libswim.a: $(call objs,$(V_plain),$(LIB_SRC))
	@rm -f $@
	$(Q)ar rcs $@ $^
$(V_san)/libswim.a: $(call objs,$(V_san),$(LIB_SRC))
	@rm -f $@
	$(Q)ar rcs $@ $^

bin/swim: $(V_plain)/cli/swim.o $(V_plain)/libswim.a
	@mkdir -p bin
	$(Q)$(CC) $(OPT) $(OMP) -o $@ $^ $(DEP_LIBS)

# the stand-in tracker that makes the fit example's data (scripts/make-fit-example.sh)
bin/tracker: scripts/tracker.c model/swim_rng.h format/swim_number.c | build/deps.stamp
	@mkdir -p bin
	$(Q)$(CC) $(STD) $(WARN) $(OPT) -Ibase -Iformat -Imodel -o $@ scripts/tracker.c \
	    format/swim_number.c -lm

$(V_san)/bin/swim: $(V_san)/cli/swim.o $(V_san)/libswim.a
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(OMP) $(SAN_FLAGS) -o $@ $^ $(DEP_LIBS)

# ThreadSanitizer: clang with LLVM's OpenMP runtime, whose Archer tool tells
# TSan about OpenMP's own synchronisation (libgomp would give false reports).
V_tsan   := build/tsan
TSAN_CC  := clang
TSAN_FLAGS := -fsanitize=thread -fno-omit-frame-pointer
ARCHER = $(firstword $(wildcard /usr/lib/llvm-*/lib/libarcher.so))
TSAN_ENV = TSAN_OPTIONS='halt_on_error=1 ignore_noninstrumented_modules=1' \
           OMP_TOOL_LIBRARIES=$(ARCHER) OMP_NUM_THREADS=2
$(V_tsan)/%.o: %.c | build/deps.stamp
	@mkdir -p $(dir $@)
	@$(if $(V),true,echo "  CC tsan $<")
	$(Q)$(TSAN_CC) $(STD) $(WARN) -O1 -g -fopenmp $(TSAN_FLAGS) $(call includes,$<) $(DEP_CFLAGS) $(TEST_CFLAGS) -MMD -MP -c $< -o $@
$(V_tsan)/libswim.a: $(call objs,$(V_tsan),$(LIB_SRC))
	@rm -f $@
	$(Q)ar rcs $@ $^

# ---- tests ---------------------------------------------------------------
TEST_NAMES := $(notdir $(basename $(TEST_SRC)))
PLAIN_TESTS := $(addprefix $(V_plain)/tests/,$(TEST_NAMES))
SAN_TESTS   := $(addprefix $(V_san)/tests/,$(TEST_NAMES))

$(V_plain)/tests/%: $(V_plain)/tests/unit/%.o $(call objs,$(V_plain),$(TEST_SUPPORT)) $(V_plain)/libswim.a
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(OPT) $(OMP) -o $@ $^ $(DEP_LIBS) $(TEST_LIBS)
$(V_san)/tests/%: $(V_san)/tests/unit/%.o $(call objs,$(V_san),$(TEST_SUPPORT)) $(V_san)/libswim.a
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(OMP) $(SAN_FLAGS) -o $@ $^ $(DEP_LIBS) $(TEST_LIBS)
$(V_tsan)/tests/%: $(V_tsan)/tests/unit/%.o $(call objs,$(V_tsan),$(TEST_SUPPORT)) $(V_tsan)/libswim.a
	@mkdir -p $(dir $@)
	$(Q)$(TSAN_CC) -fopenmp $(TSAN_FLAGS) -o $@ $^ $(DEP_LIBS) $(TEST_LIBS)
$(V_tsan)/bin/swim: $(V_tsan)/cli/swim.o $(V_tsan)/libswim.a
	@mkdir -p $(dir $@)
	$(Q)$(TSAN_CC) -fopenmp $(TSAN_FLAGS) -o $@ $^ $(DEP_LIBS)
TSAN_TESTS := $(addprefix $(V_tsan)/tests/,$(TEST_NAMES))

# Two at a time (the machine's cores), each suite's lines kept together;
# valgrind, the longest, first, so that the others fill the other core.
TEST_JOBS ?= 2
test: build/deps.stamp
	@$(MAKE) --no-print-directory -j$(TEST_JOBS) --output-sync=target valgrind unit-tests \
	    tsan-tests cli-tests hostile-tests firmware-tests drive-tests regression-tests fuzz-short \
	    plot-tests doc-tests

# The unit tests and a map identification (OpenMP on 2 threads) under TSan.
tsan-tests: $(TSAN_TESTS) $(V_tsan)/bin/swim
	@[ -n "$(ARCHER)" ] || { echo "tsan-tests: LLVM's libarcher.so not found (libomp-dev)" >&2; exit 1; }
	@$(TSAN_ENV) sh tests/run-unit.sh $(TSAN_TESTS)
	@printf '[map]\npoints = 15\nh0_points = 5\n' >$(V_tsan)/identify.ini
	@$(TSAN_ENV) $(V_tsan)/bin/swim identify $(V_tsan)/identify.ini -o $(V_tsan)/map.csv 2>$(V_tsan)/identify.log || \
	    { cat $(V_tsan)/identify.log >&2; exit 1; }
	@echo "tsan: unit tests and map identification on 2 threads, no data race"

# the figures as PNG, their marks counted (tests/plots)
PNG_COUNT := $(V_plain)/tests/png_count
$(PNG_COUNT): tests/plots/png_count.c | build/deps.stamp
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(STD) $(WARN) $(OPT) -o $@ $< $$(pkg-config --cflags --libs libpng)

plot-tests: bin/swim $(PNG_COUNT)
	@sh tests/plots/run.sh bin/swim $(PNG_COUNT)

# every command of the README and docs/*.md, as written, in a scratch copy
doc-tests: bin/swim build/fw-deps.stamp
	@sh tests/doc-examples.sh build/doc-examples

regression-tests: bin/swim
	@sh tests/regression/run.sh bin/swim
	@sh tests/regression/fleet.sh bin/swim

# Rewrite the regression baseline: only after a change meant to move the
# figures (tests/README.md).
regress-update: bin/swim
	@sh tests/regression/run.sh bin/swim update
	@sh tests/regression/fleet.sh bin/swim update

hostile-tests: bin/swim
	@sh tests/hostile/run.sh bin/swim

firmware-tests: bin/swim $(V_san)/bin/swim
	@SWIM_SAN=$(V_san)/bin/swim sh tests/firmware/run.sh bin/swim build/firmware-test

# swim drive against swim tank: two processes, a pseudo-terminal, UDP on 127.0.0.1
drive-tests: bin/swim $(V_san)/bin/swim $(PNG_COUNT)
	@SWIM_SAN=$(V_san)/bin/swim PNG_COUNT=$(PNG_COUNT) sh tests/drive/run.sh bin/swim build/drive-test
	@sh tests/drive/fleet.sh bin/swim build/drive-test-fleet

unit-tests: $(PLAIN_TESTS) $(SAN_TESTS)
	@sh tests/run-unit.sh $(PLAIN_TESTS) $(SAN_TESTS)

cli-tests: bin/swim $(V_san)/bin/swim bin/tracker
	+@sh tests/cli/run.sh bin/swim
	+@sh tests/cli/run.sh $(V_san)/bin/swim
	@sh tests/cli/fit.sh bin/swim bin/tracker road
	@sh tests/cli/fit.sh $(V_san)/bin/swim bin/tracker
	@sh tests/cli/water.sh bin/swim
	@sh tests/cli/fleet.sh bin/swim
	@sh tests/cli/fleet.sh $(V_san)/bin/swim quick
	@sh tests/cli/cluster.sh bin/swim
	+@sh tests/docs.sh build/docs bin/swim
	+@sh tests/layers.sh $(V_plain)

# ---- installation ---------------------------------------------------------
# The man page is made from the help texts (help2man, among DEB_PKGS: the
# tests make it too), so it says what the program says.
PREFIX ?= /usr/local
build/swim.1: bin/swim scripts/man-page.sh build/deps.stamp
	@sh scripts/man-page.sh bin/swim $@
install: bin/swim build/swim.1
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 bin/swim $(DESTDIR)$(PREFIX)/bin/swim
	install -m 644 build/swim.1 $(DESTDIR)$(PREFIX)/share/man/man1/swim.1
uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/swim $(DESTDIR)$(PREFIX)/share/man/man1/swim.1

# ---- the default scenario ------------------------------------------------
DEMO_OUT := out/demo
demo: build/deps.stamp
	@$(MAKE) --no-print-directory bin/swim
	./bin/swim run scenarios/square.ini -d $(DEMO_OUT)
	@echo "demo: outputs in $(DEMO_OUT)/ (trajectory.csv, cycles.csv, summary.json, plot.svg)"
	@sh scripts/build-firmware.sh ./bin/swim scenarios/square.ini build/firmware/demo \
	    >build/firmware-demo.log 2>&1 || { cat build/firmware-demo.log >&2; exit 1; }
	@sh scripts/keep-firmware.sh ./bin/swim scenarios/square.ini build/firmware/demo

clean:
	rm -rf build bin out

-include $(shell find build -name '*.d' 2>/dev/null)

# ---- the paper's figures, as quoted in the README ------------------------
figures: bin/swim
	@sh scripts/paper-figures.sh out/figures

# ---- benchmarks: figures, never a pass/fail on time ------------------------
# SUNDIALS is for the benchmarks against it only, never the product (GSL's
# rk8pd is the product's default integrator; the benchmarks also run GSL's others).
BENCH_PKGS := libsundials-dev
BENCH_SRC := $(wildcard bench/bench_*.c)
BENCH_BINS := $(patsubst bench/%.c,$(V_plain)/bench/%,$(BENCH_SRC))
BENCH_SUPPORT := $(call objs,$(V_plain),bench/ode_problem.c bench/ode_gsl.c bench/ode_cvode.c)
BENCH_LIBS = -lsundials_cvode -lsundials_nvecserial \
             -lsundials_sunlinsoldense -lsundials_sunmatrixdense -lsundials_sunnonlinsolfixedpoint
$(V_plain)/bench/%: $(V_plain)/bench/%.o $(BENCH_SUPPORT) $(V_plain)/libswim.a
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(OPT) $(OMP) -o $@ $^ $(DEP_LIBS) $(BENCH_LIBS)

build/bench-deps.stamp: scripts/ensure-deps.sh Makefile
	@mkdir -p build
	@sh scripts/ensure-deps.sh $(BENCH_PKGS)
	@touch $@

bench: build/deps.stamp build/bench-deps.stamp build/fw-deps.stamp
	@$(MAKE) --no-print-directory $(BENCH_BINS) bin/swim bin/tracker
	@sh scripts/bench.sh $(BENCH_BINS)

# ---- closed-loop comparison tables of the README ----------------------------
# the scenarios with mpc, pid and open; then every course with mpc, mpc
# without the estimator and pid, NLopt's time budget off
compare: build/deps.stamp
	@$(MAKE) --no-print-directory bin/swim
	@sh scripts/controller-table.sh out/compare
	@echo
	@sh scripts/course-table.sh out/courses

# ---- firmware for the boards ----------------------------------------------
# The table comes from the square scenario's map (identified if missing).
FW_OUT := build/firmware
FW_SRC := firmware/swim_fw.c firmware/swim_fw_sine.c firmware/swim_link.c
AVR_FLAGS := -std=c99 -mmcu=atmega328p -Os -Wall -Wextra -Werror -ffunction-sections -fdata-sections
ARM_FLAGS := -std=c99 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os -Wall \
             -Wextra -Werror -ffreestanding -ffunction-sections -fdata-sections

build/fw-deps.stamp: scripts/ensure-deps.sh Makefile
	@mkdir -p build
	@sh scripts/ensure-deps.sh $(FW_PKGS)
	@touch $@

# make firmware SCENARIO=path.ini [TICK_HZ=100]: the Uno program for that
# scenario's robot
SCENARIO ?= scenarios/square.ini
TICK_HZ ?= 50
firmware: build/deps.stamp build/fw-deps.stamp bin/swim
	@mkdir -p $(FW_OUT)
	@AVR_FLAGS="$(AVR_FLAGS)" TICK_HZ=$(TICK_HZ) sh scripts/build-firmware.sh ./bin/swim $(SCENARIO) $(FW_OUT)
	@sh scripts/keep-firmware.sh ./bin/swim $(SCENARIO) $(FW_OUT)
	@avr-gcc $(AVR_FLAGS) -Wl,--gc-sections -Ifirmware -I$(FW_OUT) -DWITH_RUNTIME $(FW_SRC) \
	    firmware/examples/size_probe.c -o $(FW_OUT)/probe_with.elf
	@avr-gcc $(AVR_FLAGS) -Wl,--gc-sections -Ifirmware -I$(FW_OUT) firmware/examples/size_probe.c \
	    -o $(FW_OUT)/probe_without.elf
	@set -- $$(avr-size $(FW_OUT)/probe_with.elf | tail -1) $$(avr-size $(FW_OUT)/probe_without.elf | tail -1); \
	    echo "== ATmega328P: runtime + table alone: $$(($$1 + $$2 - $$7 - $$8)) bytes of flash (budget 4096),"\
	    "$$(($$2 + $$3 - $$8 - $$9)) bytes of static RAM (budget 256)"
	@for f in $(FW_SRC); do arm-none-eabi-gcc $(ARM_FLAGS) -Ifirmware -I$(FW_OUT) -c $$f \
	    -o $(FW_OUT)/$$(basename $$f .c).arm.o || exit 1; done
	@printf '#include "swim_table.h"\nconst swim_fw_table_q15 swim_table = SWIM_TABLE_INIT;\n' > $(FW_OUT)/table.c
	@arm-none-eabi-gcc $(ARM_FLAGS) -Ifirmware -I$(FW_OUT) -c $(FW_OUT)/table.c -o $(FW_OUT)/table.arm.o
	@echo "== Cortex-M4 (arm-none-eabi-gcc -Os): runtime and table objects (text = flash, data + bss = RAM)"
	@arm-none-eabi-size -t $(FW_OUT)/*.arm.o

# ---- hostile input: libFuzzer (clang) and valgrind ------------------------
FUZZ_CC := clang
FUZZ_FLAGS := -std=c11 -D_DEFAULT_SOURCE -g -O1 -fopenmp -fsanitize=fuzzer-no-link,address,undefined
V_fuzz := build/fuzz
FUZZ_LIB_SRC := $(BASE_SRC) $(FORMAT_SRC) $(MODEL_SRC) $(IO_SRC) $(CTRL_SRC) $(HOST_SRC) $(PLANNER_SRC) $(FIT_SRC) $(FIRMWARE_SRC) \
                sitl/swim_faults.c sitl/swim_tank_settings.c drive/swim_drive_settings.c \
                run/swim_campaign.c run/swim_campaign_file.c run/swim_scenario.c \
                run/swim_scenario_checks.c run/swim_scenario_parts.c run/swim_key_docs.c
$(V_fuzz)/%.o: %.c | build/deps.stamp
	@mkdir -p $(dir $@)
	@$(if $(V),true,echo "  CC fuzz $<")
	$(Q)$(FUZZ_CC) $(FUZZ_FLAGS) $(WARN) $(call includes,$<) $(DEP_CFLAGS) -MMD -MP -c $< -o $@
$(V_fuzz)/fuzz_%: $(V_fuzz)/tests/fuzz/fuzz_%.o $(call objs,$(V_fuzz),$(FUZZ_LIB_SRC))
	$(Q)$(FUZZ_CC) -fopenmp -fsanitize=fuzzer,address,undefined -o $@ $^ $(DEP_LIBS)

FUZZ_NAMES := scenario map table campaign track
FUZZERS := $(addprefix $(V_fuzz)/fuzz_,$(FUZZ_NAMES))
FUZZ_TIME ?= 120
# a fuzzer's run: its seed corpus copied to a working corpus it may grow
define run_fuzzer
	@mkdir -p $(V_fuzz)/corpus-$(1)
	@cp -n tests/fuzz/corpus/$(1)/* $(V_fuzz)/corpus-$(1)/ 2>/dev/null || true
	@$(V_fuzz)/fuzz_$(1) -max_total_time=$(2) -max_len=4096 -timeout=10 \
	    -artifact_prefix=$(V_fuzz)/crash-$(1)- $(V_fuzz)/corpus-$(1) 2>$(V_fuzz)/$(1).log || \
	    { tail -30 $(V_fuzz)/$(1).log; exit 1; }
	@echo "fuzz $(1): $$(sed -n 's/^Done \([0-9]*\) runs.*/\1 runs/p' $(V_fuzz)/$(1).log), no crash"
endef

fuzz: build/deps.stamp
	@$(MAKE) --no-print-directory $(FUZZERS)
	$(call run_fuzzer,scenario,$(FUZZ_TIME))
	$(call run_fuzzer,map,$(FUZZ_TIME))
	$(call run_fuzzer,table,$(FUZZ_TIME))
	$(call run_fuzzer,campaign,$(FUZZ_TIME))
	$(call run_fuzzer,track,$(FUZZ_TIME))

# the bounded run inside make test
fuzz-short: build/deps.stamp
	@$(MAKE) --no-print-directory $(FUZZERS)
	$(call run_fuzzer,scenario,10)
	$(call run_fuzzer,map,10)
	$(call run_fuzzer,table,10)
	$(call run_fuzzer,campaign,10)
	$(call run_fuzzer,track,10)

valgrind: bin/swim $(PLAIN_TESTS)
	@sh tests/valgrind.sh bin/swim $(PLAIN_TESTS)
