# subshade build.  `make` builds the library and build/subshade;
# `make demo` runs the main job; `make test` builds and runs every test.
CC      ?= cc
CXX     ?= c++
PREFIX  ?= /usr/local
BUILD   ?= build
OPT     ?= -O2
SAN     ?=
WARN    := -Wall -Wextra -Wpedantic -Werror
FT_CFLAGS := $(shell pkg-config --cflags freetype2 2>/dev/null)
FT_LIBS   := $(shell pkg-config --libs freetype2 2>/dev/null || echo -lfreetype)
CFLAGS  ?= $(OPT) -g
# Every object lists the headers it includes in its .d file (-MMD -MP).
BASE_CFLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L $(WARN) $(CFLAGS) $(SAN) -fPIC -pthread -MMD -MP
LIB_CFLAGS  := $(BASE_CFLAGS) -Iinclude -Isrc
TEST_CFLAGS := $(LIB_CFLAGS) -Itests -Itests/support
BENCH_CFLAGS := $(LIB_CFLAGS) -Ibench -O3
# The version has one definition, in include/subshade/core.h.
VERSION := $(shell sed -n 's/^\#define SS_VERSION_STRING "\(.*\)"/\1/p' include/subshade/core.h)
OSD_INC := /usr/include/opensubdiv/far/topologyRefiner.h
HAVE_OSD := $(if $(wildcard $(OSD_INC)),1,0)

# Three libraries, split by what they link: the core (libc, libm and
# pthreads only), the renderer (libpng, FreeType) and the analysis (LAPACK;
# its plots draw through the renderer).
CORE_DIRS     := core mesh io rules refine limit shade
CORE_SRC      := $(sort $(foreach d,$(CORE_DIRS),$(wildcard src/$(d)/*.c)))
RENDER_SRC    := $(sort $(wildcard src/render/*.c))
ANALYSIS_SRC  := $(sort $(wildcard src/analysis/*.c))
CORE_OBJ      := $(CORE_SRC:%.c=$(BUILD)/%.o)
RENDER_OBJ    := $(RENDER_SRC:%.c=$(BUILD)/%.o)
ANALYSIS_OBJ  := $(ANALYSIS_SRC:%.c=$(BUILD)/%.o)
CORE_LIBS     := -lm -pthread
RENDER_LIBS   := -lpng $(FT_LIBS)
ANALYSIS_LIBS := -llapack
CLI_LIBS      := -lz
# Static archives in link order, and everything they need.
LIB_A  := $(BUILD)/libsubshade-analysis.a $(BUILD)/libsubshade-render.a $(BUILD)/libsubshade.a
LIB_SO := $(BUILD)/libsubshade.so $(BUILD)/libsubshade-render.so $(BUILD)/libsubshade-analysis.so
LDLIBS := $(ANALYSIS_LIBS) $(RENDER_LIBS) $(CORE_LIBS)
PC_IN  := $(wildcard pkgconfig/*.pc.in)

CLI_SRC  := $(sort $(wildcard cli/*.c))
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/%.o) $(BUILD)/viewer/page.o
TEST_SRC := $(sort $(wildcard tests/test_*.c))
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_SUPPORT_SRC := $(sort $(wildcard tests/support/*.c))
TEST_SUPPORT_OBJ := $(TEST_SUPPORT_SRC:%.c=$(BUILD)/%.o)
OSD_SRC  := $(sort $(wildcard tests/osd/*.cpp))
OSD_BIN  := $(if $(filter 1,$(HAVE_OSD)),$(OSD_SRC:tests/osd/%.cpp=$(BUILD)/tests/osd/%))
# bench/peers/: the refinement peers' pipelines, shared by the programs that
# run one peer per process and by pair_refine, which runs both in one.
BENCH_SRC := $(filter-out bench/pair_refine.c,$(sort $(wildcard bench/*.c)))
BENCH_BIN := $(BENCH_SRC:bench/%.c=$(BUILD)/bench/%)
BENCH_OSD_SRC := $(sort $(wildcard bench/*.cpp))
BENCH_OSD_BIN := $(if $(filter 1,$(HAVE_OSD)),$(BENCH_OSD_SRC:bench/%.cpp=$(BUILD)/bench/%) $(BUILD)/bench/pair_refine)

.PHONY: all all-tests demo test test-san lib cli bench bench-programs fuzz install clean deps
# Keep the test support and bench peer objects between runs.
.SECONDARY:
all: lib $(BUILD)/subshade
lib: $(LIB_A) $(LIB_SO)

$(BUILD)/src/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(CC) $(LIB_CFLAGS) $(OBJ_CFLAGS) -c $< -o $@
$(RENDER_OBJ): OBJ_CFLAGS := $(FT_CFLAGS)

$(BUILD)/cli/%.o: cli/%.c
	@mkdir -p $(dir $@)
	$(CC) $(LIB_CFLAGS) -c $< -o $@

$(BUILD)/tests/support/%.o: tests/support/%.c
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -c $< -o $@

$(BUILD)/libsubshade.a: $(CORE_OBJ)
$(BUILD)/libsubshade-render.a: $(RENDER_OBJ)
$(BUILD)/libsubshade-analysis.a: $(ANALYSIS_OBJ)
$(LIB_A):
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

# Shared libraries: --no-undefined proves each links with only what it names.
SO_LINK = $(CC) $(SAN) -shared -Wl,--no-undefined -Wl,-soname,$(notdir $@) -o $@
$(BUILD)/libsubshade.so: $(CORE_OBJ)
	$(SO_LINK) $^ $(CORE_LIBS)
$(BUILD)/libsubshade-render.so: $(RENDER_OBJ) $(BUILD)/libsubshade.so
	$(SO_LINK) $(RENDER_OBJ) -L$(BUILD) -lsubshade $(RENDER_LIBS) $(CORE_LIBS)
$(BUILD)/libsubshade-analysis.so: $(ANALYSIS_OBJ) $(BUILD)/libsubshade-render.so $(BUILD)/libsubshade.so
	$(SO_LINK) $(ANALYSIS_OBJ) -L$(BUILD) -lsubshade-render -lsubshade $(ANALYSIS_LIBS) $(CORE_LIBS)

$(BUILD)/subshade: $(CLI_OBJ) $(LIB_A)
	$(CC) $(SAN) -o $@ $(CLI_OBJ) $(LIB_A) $(LDLIBS) $(CLI_LIBS)

$(BUILD)/tests/%: tests/%.c $(TEST_SUPPORT_OBJ) $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -o $@ $< $(TEST_SUPPORT_OBJ) $(LIB_A) $(LDLIBS)

# Linked against the core library and its three system libraries alone.
$(BUILD)/tests/test_core_only: tests/test_core_only.c $(BUILD)/libsubshade.a $(BUILD)/libsubshade.so
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -o $@ $< $(BUILD)/libsubshade.a $(CORE_LIBS)

$(BUILD)/tests/osd/%: tests/osd/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) -std=c++14 -O2 -Wall -Wextra -MMD -MP -o $@ $< -losdCPU

$(BUILD)/bench/%: bench/%.c $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(BENCH_CFLAGS) -o $@ $< $(LIB_A) $(LDLIBS)

$(BUILD)/bench/bench_refine: bench/bench_refine.c $(BUILD)/bench/peers/ours_refine.o \
		$(BUILD)/bench/peers/bench_run.o $(BUILD)/libsubshade.a
	@mkdir -p $(dir $@)
	$(CC) $(BENCH_CFLAGS) -o $@ $< $(BUILD)/bench/peers/ours_refine.o $(BUILD)/bench/peers/bench_run.o \
		$(BUILD)/libsubshade.a $(CORE_LIBS)

$(BUILD)/bench/peers/%.o: bench/peers/%.c
	@mkdir -p $(dir $@)
	$(CC) $(BENCH_CFLAGS) -c $< -o $@

$(BUILD)/bench/peers/osd_refine.o: bench/peers/osd_refine.cpp
	@mkdir -p $(dir $@)
	$(CXX) -std=c++14 -O3 -Wall -Wextra -MMD -MP -c $< -o $@

$(BUILD)/bench/pair_refine: bench/pair_refine.c $(BUILD)/bench/peers/ours_refine.o $(BUILD)/bench/peers/osd_refine.o \
		$(BUILD)/bench/peers/bench_run.o $(BUILD)/libsubshade.a
	@mkdir -p $(dir $@)
	$(CC) $(BENCH_CFLAGS) -o $@ $< $(BUILD)/bench/peers/ours_refine.o $(BUILD)/bench/peers/osd_refine.o \
		$(BUILD)/bench/peers/bench_run.o $(BUILD)/libsubshade.a $(CORE_LIBS) -losdCPU -lstdc++

# The renderer's peer draws through Mesa (EGL + OpenGL ES); only it links them.
$(BUILD)/bench/render_peer: bench/render_peer.c $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(BENCH_CFLAGS) -o $@ $< $(LIB_A) $(LDLIBS) -lEGL -lGLESv2

$(BUILD)/bench/osd_peer: bench/osd_peer.cpp $(BUILD)/bench/peers/osd_refine.o $(BUILD)/bench/peers/bench_run.o
	@mkdir -p $(dir $@)
	$(CXX) -std=c++14 -O3 -Wall -Wextra -MMD -MP -Ibench -o $@ $< $(BUILD)/bench/peers/osd_refine.o \
		$(BUILD)/bench/peers/bench_run.o -losdCPU

# The viewer page of `subshade view`: three.js and lil-gui from npm (pinned in
# viewer/package-lock.json) and viewer/viewer.js, bundled into a C source.
$(BUILD)/viewer/page.c: viewer/build.sh viewer/bundle.mjs viewer/page.html viewer/viewer.js \
		viewer/package.json viewer/package-lock.json
	sh viewer/build.sh $(BUILD)/viewer

$(BUILD)/viewer/page.o: $(BUILD)/viewer/page.c cli/view_page.h
	$(CC) $(LIB_CFLAGS) -Icli -c $< -o $@

deps:
	@sh tools/ensure-deps.sh

demo: deps
	$(MAKE) all
	@mkdir -p out
	$(BUILD)/subshade demo --out out

test: deps
	$(MAKE) all-tests
	$(if $(SAN),,$(MAKE) python)
	BUILD=$(BUILD) HAVE_OSD=$(HAVE_OSD) sh tests/run_tests.sh

all-tests: all $(TEST_BIN) $(OSD_BIN) $(BUILD)/tools/failalloc.so gltf-validator

# The Khronos glTF-Validator for tests/test_gltf.c, pinned in tests/gltf/package-lock.json
# (skipped with a message when node/npm are missing; the test then says why it skips).
.PHONY: gltf-validator
gltf-validator:
	@sh tests/gltf/install.sh $(BUILD)/gltf

# The allocation-failure shim for tests/test_cli_oom.c: never sanitized (the
# sanitizers bring their own malloc).
$(BUILD)/tools/failalloc.so: tools/failalloc.c
	@mkdir -p $(dir $@)
	$(CC) -std=c11 $(WARN) -O2 -shared -fPIC -o $@ $<

# The same tests under AddressSanitizer and UndefinedBehaviorSanitizer.
test-san:
	$(MAKE) BUILD=build-san OPT=-O1 SAN="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" test

# `make bench` builds the benchmark programs and prints the tables (bench/run.sh).
bench-programs: all $(BENCH_BIN) $(BENCH_OSD_BIN)
bench: bench-programs
	BUILD=$(BUILD) SKIP_BUILD=1 sh bench/run.sh

fuzz:
	$(MAKE) -f fuzz/Makefile

install: all
	install -d $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include/subshade $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 $(LIB_A) $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(LIB_SO) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/subshade.h $(DESTDIR)$(PREFIX)/include/
	install -m 644 include/subshade/*.h $(DESTDIR)$(PREFIX)/include/subshade/
	install -m 755 $(BUILD)/subshade $(DESTDIR)$(PREFIX)/bin/
	for pc in $(PC_IN); do \
		sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' $$pc > $(DESTDIR)$(PREFIX)/lib/pkgconfig/$$(basename $$pc .in); \
	done
	if $(PYTHON) -c 'import numpy' 2>/dev/null; then $(MAKE) python-install; \
	else echo "subshade: $(PYTHON) has no numpy (python3-numpy): Python package not installed"; fi

clean:
	rm -rf build build-san out

include python/python.mk
-include $(wildcard $(BUILD)/*/*.d $(BUILD)/*/*/*.d $(BUILD)/*/*/*/*.d)
