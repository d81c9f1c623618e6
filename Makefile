# Front door: `make run` and `make test` work on a fresh Debian 12 machine.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
DEBIAN_PACKAGES := cmake make g++ pkg-config libeigen3-dev nlohmann-json3-dev libcli11-dev \
                   libgtest-dev libgmock-dev libbenchmark-dev libbullet-dev libsqlite3-dev \
                   libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc \
                   prometheus-cpp-dev libcivetweb-dev
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
COMOTCTL := $(BUILD_DIR)/clients/comotctl/comotctl

.PHONY: deps build run test bench knowledge-base policy source-statistics comot-report paper clean

deps:
	@missing=$$(for p in $(DEBIAN_PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing missing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	fi

build: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Starts comotd with the artefacts built into it (database ./var/comot.db; reads open, mutating
# calls need COMOT_TOKEN); it prints its gRPC and HTTP addresses and serves until Ctrl-C.
run: build
	$(BUILD_DIR)/server/comotd --allow-anonymous-reads

# The engine demonstration (what `make run` did before the server).
.PHONY: demo
demo: build
	$(COMOTCTL) demo

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	./bench/run_all.sh $(BUILD_DIR)

# Regenerates data/knowledge_base.json from its fixed seed (under a minute on 2 cores), then
# rebuilds so the binaries embed it.
knowledge-base: build
	$(COMOTCTL) kb train --out data/knowledge_base.json
	$(MAKE) build

# Trains the shipped CoMoT policy (2000 episodes, seed 1; about 2 minutes on 2 cores) and its
# learning curve, then rebuilds so the binaries embed it.
policy: build
	$(COMOTCTL) policy train --out data/comot_policy.json
	$(MAKE) build

# Summarises the labelled boid data set (4 M rows, the knowledge base's seed) per class and view:
# data/source_statistics.json, the boid side of every transfer library; then rebuilds to embed it.
source-statistics: build
	$(COMOTCTL) transfer source-statistics --out data/source_statistics.json
	$(MAKE) build

# Evaluates untuned, random search, hill-climbing and CoMoT on 200 held-out starts: docs/comot.md.
comot-report: build
	$(COMOTCTL) policy evaluate --report docs/comot.md

# The paper's experiments (Fig. 6–9, Tables 3–4, timings) on both platform simulations, 5 seeds:
# docs/results.md with its figures.
paper: build
	$(COMOTCTL) paper --out docs/results.md

clean:
	rm -rf $(BUILD_DIR)
