# The Python package (python/): `make python` builds it into $(BUILD)/python,
# `make python-install` copies it into PYSITE.  Included by the Makefile.
PYTHON  ?= /usr/bin/python3
# Not -Wpedantic: numpy's C API is a table of object pointers cast to function
# pointers, which ISO C (not POSIX) forbids.
PY_CFLAGS = -std=c11 $(filter-out -Wpedantic,$(WARN)) $(CFLAGS) -fPIC -Iinclude \
            -I$(shell $(PYTHON) -c 'import sysconfig; print(sysconfig.get_paths()["include"])') \
            -I$(shell $(PYTHON) -c 'import numpy; print(numpy.get_include())')
# Debian's interpreter looks in /usr/lib/python3/dist-packages and
# PREFIX/lib/python3.X/dist-packages (PREFIX = /usr/local); elsewhere set PYTHONPATH.
PYSITE  ?= $(if $(filter /usr,$(PREFIX)),/usr/lib/python3/dist-packages,$(PREFIX)/lib/python$(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])')/dist-packages)
PY_SRC  := $(sort $(wildcard python/subshade/*.py))
PY_EXT_SRC := $(sort $(wildcard python/ext/*.c))
PY_OUT  := $(PY_SRC:python/%=$(BUILD)/python/%) $(BUILD)/python/subshade/_subshade.so

.PHONY: python python-install
python: $(PY_OUT)

# libsubshade.a linked in: the module needs no library path at run time.
$(BUILD)/python/subshade/_subshade.so: $(PY_EXT_SRC) python/ext/ext.h $(BUILD)/libsubshade.a $(wildcard include/subshade/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(PY_CFLAGS) -shared -o $@ $(PY_EXT_SRC) $(BUILD)/libsubshade.a $(LDLIBS)

$(BUILD)/python/subshade/%.py: python/subshade/%.py
	@mkdir -p $(dir $@)
	cp $< $@

python-install: python
	install -d $(DESTDIR)$(PYSITE)/subshade
	install -m 644 $(PY_OUT) $(DESTDIR)$(PYSITE)/subshade/
