# C / C++ builds of benches/compare/run.sh (which passes the variables below); up-to-date checks by
# make, so a second run recompiles nothing unless a source, the CasADi C or the flags changed.
#   make -f benches/compare/Makefile OUT=... CASADI_SRC=... PIN_INC=... EIGEN_INC=... TARGETS
# Variants: native (-march=native, for timing) and v3 (-march=x86-64-v3, for callgrind: valgrind
# cannot run AVX-512 code).
SRC := $(dir $(lastword $(MAKEFILE_LIST)))
OUT ?= target/bench-compare
CASADI_SRC ?= $(OUT)/casadi-c
ifeq ($(origin CC),default)
CC := gcc
endif
ifeq ($(origin CXX),default)
CXX := g++
endif
FUNCS := centroidal_map centroidal_map_time_variation centroidal_map_and_time_variation \
         centroidal_momentum center_of_mass mass_matrix rnea aba
MARCH_native := -march=native
MARCH_v3 := -march=x86-64-v3
CFLAGS_CASADI := -O3
# The wheel's INTERFACE_COMPILE_DEFINITIONS (lib/cmake/pinocchio/pinocchioTargets.cmake), without
# PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: every template is instantiated here, nothing is linked.
PIN_DEFS := -DNDEBUG -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
            -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
CXXFLAGS_PIN := -std=c++17 -O3 $(PIN_DEFS) -isystem $(PIN_INC) -isystem $(EIGEN_INC) -I$(SRC)
# The generator of CasADi C from Pinocchio's templates on casadi::SX (pinocchio_casadi_gen.cpp):
# links the casadi wheel's libcasadi; -O1 (it runs once, for under a second; -O3 only costs compile time).
PIN_CASADI_SRC ?= $(OUT)/pin-casadi-c
CXXFLAGS_GEN := -std=c++17 -O1 $(PIN_DEFS) -isystem $(PIN_INC) -isystem $(EIGEN_INC) -isystem $(CASADI_DIR)/include -I$(SRC)
LDFLAGS_GEN := -L$(CASADI_DIR) -lcasadi -Wl,-rpath,$(CASADI_DIR)

.PHONY: casadi-native casadi-v3 pincasadi-native pincasadi-v3 pinocchio-native pinocchio-v3 pinocchio-casadi-gen FORCE
casadi-native: $(OUT)/casadi-native/casadi_bench
casadi-v3: $(OUT)/casadi-v3/casadi_bench
pincasadi-native: $(OUT)/pincasadi-native/casadi_bench
pincasadi-v3: $(OUT)/pincasadi-v3/casadi_bench
pinocchio-casadi-gen: $(OUT)/pinocchio-casadi-gen/pinocchio_casadi_gen
pinocchio-native: $(OUT)/pinocchio-native/pinocchio_bench
pinocchio-v3: $(OUT)/pinocchio-v3/pinocchio_bench

# A stamp per build that changes only when its command line or compiler does, so that a change of
# flags rebuilds and nothing else does.
$(OUT)/%/flags: FORCE
	@mkdir -p $(@D)
	@v=$*; case $$v in casadi-*|pincasadi-*) c="$(CC) $(CFLAGS_CASADI)";; pinocchio-casadi-gen) c="$(CXX) $(CXXFLAGS_GEN) $(LDFLAGS_GEN)";; *) c="$(CXX) $(CXXFLAGS_PIN)";; esac; \
	 m=$${v#*-}; [ $$m = native ] && c="$$c $(MARCH_native)" || c="$$c $(MARCH_v3)"; \
	 cc=$${c%% *}; echo "$$c | $$($$cc --version | head -n 1)" > $@.new; \
	 if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi

# $(1): native | v3; $(2): casadi (C of our graphs) | pincasadi (C of Pinocchio's); $(3): its C sources
define casadi_variant
$(OUT)/$(2)-$(1)/%.o: $(3)/%.c $(OUT)/$(2)-$(1)/flags
	$(CC) $(CFLAGS_CASADI) $(MARCH_$(1)) -c $$< -o $$@
$(OUT)/$(2)-$(1)/casadi_bench: $(SRC)casadi_bench.c $(SRC)bench_common.h $(OUT)/$(2)-$(1)/flags \
		$(FUNCS:%=$(OUT)/$(2)-$(1)/%.o)
	$(CC) $(CFLAGS_CASADI) $(MARCH_$(1)) -I$(SRC) -I$(3) $$< $(FUNCS:%=$(OUT)/$(2)-$(1)/%.o) -lm -o $$@
endef
$(eval $(call casadi_variant,native,casadi,$(CASADI_SRC)))
$(eval $(call casadi_variant,v3,casadi,$(CASADI_SRC)))
$(eval $(call casadi_variant,native,pincasadi,$(PIN_CASADI_SRC)))
$(eval $(call casadi_variant,v3,pincasadi,$(PIN_CASADI_SRC)))

$(OUT)/pinocchio-casadi-gen/pinocchio_casadi_gen: $(SRC)pinocchio_casadi_gen.cpp $(SRC)pinocchio_model.hpp \
		$(SRC)bench_common.h $(OUT)/pinocchio-casadi-gen/flags
	$(CXX) $(CXXFLAGS_GEN) $< $(LDFLAGS_GEN) -o $@.tmp && mv $@.tmp $@

define pinocchio_variant
$(OUT)/pinocchio-$(1)/pinocchio_bench: $(SRC)pinocchio_bench.cpp $(SRC)pinocchio_model.hpp $(SRC)bench_common.h \
		$(OUT)/pinocchio-$(1)/flags
	$(CXX) $(CXXFLAGS_PIN) $(MARCH_$(1)) $$< -o $$@.tmp && mv $$@.tmp $$@
endef
$(eval $(call pinocchio_variant,native))
$(eval $(call pinocchio_variant,v3))
