# fuzz/Makefile - the libFuzzer target for the mesh readers (needs clang with
# libFuzzer).  Run from the repository root: `make fuzz` (outputs in
# build-fuzz/), then fuzz/run.sh [SECONDS].
CLANG      ?= clang
FUZZ_BUILD ?= build-fuzz
FUZZ_FLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L -g -O1 -fno-omit-frame-pointer \
              -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -Iinclude -Isrc
# Only the layers the readers need: core, mesh (with the sharpness rules it reads), io.
FUZZ_SRC   := $(sort $(wildcard src/core/*.c src/mesh/*.c src/rules/*.c src/io/*.c)) fuzz/fuzz_readers.c
FUZZ_HDR   := $(wildcard include/*.h include/subshade/*.h src/core/*.h src/mesh/*.h src/rules/*.h src/io/*.h)

$(FUZZ_BUILD)/fuzz_readers: $(FUZZ_SRC) $(FUZZ_HDR)
	@mkdir -p $(FUZZ_BUILD)
	$(CLANG) $(FUZZ_FLAGS) -o $@ $(FUZZ_SRC) -lm -pthread
