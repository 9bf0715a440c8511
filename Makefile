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
ALL_CFLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L $(WARN) $(CFLAGS) $(SAN) -Iinclude -Isrc $(FT_CFLAGS) -fPIC -pthread
LDLIBS  := -lpng $(FT_LIBS) -llapack -lm -pthread
OSD_INC := /usr/include/opensubdiv/far/topologyRefiner.h
HAVE_OSD := $(if $(wildcard $(OSD_INC)),1,0)

LIB_SRC  := $(sort $(wildcard src/*/*.c))
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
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
BENCH_PEERS_H := $(wildcard bench/peers/*.h) bench/prefault.h

.PHONY: all all-tests demo test test-san lib cli bench fuzz install clean deps
all: $(BUILD)/libsubshade.a $(BUILD)/libsubshade.so $(BUILD)/subshade

$(BUILD)/%.o: %.c $(wildcard include/*.h include/subshade/*.h src/*/*.h cli/*.h tests/*.h tests/support/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests -Itests/support -c $< -o $@

$(BUILD)/libsubshade.a: $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/libsubshade.so: $(LIB_OBJ)
	$(CC) $(SAN) -shared -o $@ $^ $(LDLIBS)

$(BUILD)/subshade: $(CLI_OBJ) $(BUILD)/libsubshade.a
	$(CC) $(SAN) -o $@ $(CLI_OBJ) $(BUILD)/libsubshade.a $(LDLIBS)

$(BUILD)/tests/%: tests/%.c $(TEST_SUPPORT_OBJ) $(BUILD)/libsubshade.a tests/check.h
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests -Itests/support -o $@ $< $(TEST_SUPPORT_OBJ) $(BUILD)/libsubshade.a $(LDLIBS)

$(BUILD)/tests/osd/%: tests/osd/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) -std=c++14 -O2 -Wall -Wextra -o $@ $< -losdCPU

$(BUILD)/bench/%: bench/%.c $(BUILD)/libsubshade.a
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -O3 -o $@ $< $(BUILD)/libsubshade.a $(LDLIBS)

$(BUILD)/bench/bench_refine: bench/bench_refine.c $(BUILD)/bench/peers/ours_refine.o \
		$(BUILD)/bench/peers/bench_run.o $(BUILD)/libsubshade.a $(BENCH_PEERS_H)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Ibench -O3 -o $@ $< $(BUILD)/bench/peers/ours_refine.o $(BUILD)/bench/peers/bench_run.o \
		$(BUILD)/libsubshade.a $(LDLIBS)

$(BUILD)/bench/peers/%.o: bench/peers/%.c $(BENCH_PEERS_H) $(wildcard include/subshade/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -O3 -c $< -o $@

$(BUILD)/bench/peers/osd_refine.o: bench/peers/osd_refine.cpp $(BENCH_PEERS_H)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++14 -O3 -Wall -Wextra -c $< -o $@

$(BUILD)/bench/pair_refine: bench/pair_refine.c $(BUILD)/bench/peers/ours_refine.o $(BUILD)/bench/peers/osd_refine.o \
		$(BUILD)/bench/peers/bench_run.o $(BUILD)/libsubshade.a $(BENCH_PEERS_H)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Ibench -O3 -o $@ $< $(BUILD)/bench/peers/ours_refine.o $(BUILD)/bench/peers/osd_refine.o \
		$(BUILD)/bench/peers/bench_run.o $(BUILD)/libsubshade.a $(LDLIBS) -losdCPU -lstdc++

# The renderer's peer draws through Mesa (EGL + OpenGL ES); only it links them.
$(BUILD)/bench/render_peer: bench/render_peer.c bench/render_bench.h $(BUILD)/libsubshade.a
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -O3 -o $@ $< $(BUILD)/libsubshade.a $(LDLIBS) -lEGL -lGLESv2

$(BUILD)/bench/osd_peer: bench/osd_peer.cpp $(BUILD)/bench/peers/osd_refine.o $(BUILD)/bench/peers/bench_run.o \
		$(BENCH_PEERS_H)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++14 -O3 -Wall -Wextra -Ibench -o $@ $< $(BUILD)/bench/peers/osd_refine.o \
		$(BUILD)/bench/peers/bench_run.o -losdCPU

# The viewer page of `subshade view`: three.js and lil-gui from npm (pinned in
# viewer/package-lock.json) and viewer/viewer.js, bundled into a C source.
$(BUILD)/viewer/page.c: viewer/build.sh viewer/bundle.mjs viewer/page.html viewer/viewer.js \
		viewer/package.json viewer/package-lock.json
	sh viewer/build.sh $(BUILD)/viewer

$(BUILD)/viewer/page.o: $(BUILD)/viewer/page.c cli/view_page.h
	$(CC) $(ALL_CFLAGS) -Icli -c $< -o $@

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

all-tests: all $(TEST_BIN) $(OSD_BIN)

# The same tests under AddressSanitizer and UndefinedBehaviorSanitizer.
test-san:
	$(MAKE) BUILD=build-san OPT=-O1 SAN="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" test

bench: all $(BENCH_BIN) $(BENCH_OSD_BIN)

fuzz:
	$(MAKE) -f fuzz/Makefile

install: all
	install -d $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include/subshade $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 $(BUILD)/libsubshade.a $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(BUILD)/libsubshade.so $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/subshade.h $(DESTDIR)$(PREFIX)/include/
	install -m 644 include/subshade/*.h $(DESTDIR)$(PREFIX)/include/subshade/
	install -m 755 $(BUILD)/subshade $(DESTDIR)$(PREFIX)/bin/
	sed -e 's|@PREFIX@|$(PREFIX)|g' subshade.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/subshade.pc
	if $(PYTHON) -c 'import numpy' 2>/dev/null; then $(MAKE) python-install; \
	else echo "subshade: $(PYTHON) has no numpy (python3-numpy): Python package not installed"; fi

clean:
	rm -rf build build-san out

include python/python.mk
