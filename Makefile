# wifi_map_merge: the two commands a user needs are `make demo` and `make test`.
SHELL := /bin/bash
# ROS tools and catkin need Debian's python, not a pyenv one that may come first on PATH.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
ROOT := $(CURDIR)
WS ?= $(ROOT)/.ws
JOBS ?= 2
OUT ?= $(ROOT)/out
DEBS := $(shell grep -v '^\#' $(ROOT)/.ci/debs.txt)
SETUP := source $(WS)/devel/setup.bash
# WMM_CMAKE_ARGS: more CMake arguments, e.g. -DWMM_WERROR=ON (CI).
WMM_CMAKE_ARGS ?=
CATKIN := catkin_make -C $(WS) -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 $(WMM_CMAKE_ARGS)

.PHONY: deps build test demo bench clean format check

# Idempotent: only asks apt when a package is missing.
deps:
	@missing=$$(for p in $(DEBS); do dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "deps: installing" $$missing; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(DEBS); \
	else echo "deps: all system packages present"; fi
	@bash $(ROOT)/.ci/pip_deps.sh

# devel's python folder exists before the first configure: catkin snapshots the environment of
# the test runs then, and leaves out folders that do not exist yet (rostest nodes in Python
# would not find the package's messages).
$(WS)/src/wifi_map_merge:
	mkdir -p $(WS)/src $(WS)/devel/lib/python3/dist-packages
	ln -sfn $(ROOT) $(WS)/src/wifi_map_merge

# TARGETS narrows the build, e.g. `make build TARGETS=wmm`.
TARGETS ?= all
build: $(WS)/src/wifi_map_merge
	$(CATKIN) -j$(JOBS) $(TARGETS)

# Every test: the house rules (check), gtest and rostest through catkin, the Python suites,
# then the install space (catkin_make install into a temporary prefix, launch files started
# from there).
test: deps check build
	$(CATKIN) -j$(JOBS) tests
	$(SETUP) && $(CATKIN) -j1 run_tests > $(WS)/run_tests.log 2>&1 || (tail -50 $(WS)/run_tests.log; true)
	$(SETUP) && catkin_test_results --verbose $(WS)/build/test_results
	$(SETUP) && if ls test/python/test_*.py >/dev/null 2>&1; then /usr/bin/python3 -m pytest -q test/python; fi
	bash test/install/test_install.sh $(WS)

demo: deps build
	$(SETUP) && bash scripts/demo.sh $(OUT)

bench: deps build
	$(SETUP) && bash bench/run.sh

format:
	cd $(ROOT) && git ls-files '*.cpp' '*.h' | xargs clang-format -i

# House rules: every C++ file as .clang-format says (`make format` fixes it), no file over 500
# lines and no function over 80 (.ci/sizes lists the offenders).
check:
	cd $(ROOT) && git ls-files '*.cpp' '*.h' | xargs clang-format --dry-run --Werror
	bash $(ROOT)/.ci/sizes

clean:
	rm -rf $(WS)
