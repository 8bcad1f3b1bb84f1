# Everyday development shortcuts over CMakePresets.json (fresh machine: scripts/test.sh).
#   make build | test | debug | asan | bench | demo | clean | distclean
#   JOBS=N (default 2)   ARGS='...' extra ctest / benchmark / demo arguments
JOBS ?= 2
ARGS ?=
.DEFAULT_GOAL := build
.PHONY: build test debug asan bench demo clean distclean

build:
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

test: build
	ctest --preset release -j $(JOBS) $(ARGS)

debug:
	cmake --preset debug
	cmake --build --preset debug -j $(JOBS)
	ctest --preset debug -j $(JOBS) $(ARGS)

# Whole suite under ASan + UBSan in build-asan/ (CI runs only the unit-test executables).
asan:
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS) $(ARGS)

# Runs every benchmark executable the release build produced (build/bin/*bench*).
bench: build
	@set -e; found=0; for b in build/bin/*bench*; do \
	  [ -x "$$b" ] || continue; found=1; echo "+ $$b $(ARGS)"; "$$b" $(ARGS); done; \
	  [ $$found = 1 ] || { echo "no benchmark executables in build/bin" >&2; exit 1; }

# The README's main job (installs missing packages first; a no-op when all are present).
demo:
	JOBS=$(JOBS) scripts/demo.sh $(ARGS)

clean:
	@for d in build build-debug build-asan; do \
	  if [ -f $$d/build.ninja ]; then echo "+ cmake --build $$d --target clean"; \
	    cmake --build $$d --target clean; fi; done

distclean:
	rm -rf build build-debug build-asan
