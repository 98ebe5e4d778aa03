# Stage 7: Unscented Transform calibration (heart-ut), checked by one more simulation.
#   the observed curve ($(VOLUMES), or $(P)/volumes.csv with VOLUME_INPUT=table), the model
#   ($(P)/ep/activated.vtu, $(ED_SURFACES)) and X0 ($(P)/params.yaml, optional)
#   -> $(CAL)/utK/           iteration K: design.yaml, base.yaml (its X), runs/NNN/ (params.yaml,
#                            curves.csv, log, status), observations.csv, update.csv, ...
#      $(CAL)/verify/        the run with the calibrated parameters (on the patient's mesh), with
#                            its mesh at end-systole (end_systole.vtu)
#      $(CAL)/params.yaml    the complete calibrated parameter set (heart-simulate --params)
#      $(CAL)/errors.csv     observation,observed,simulated,error_pct of the verification run
#      $(CAL)/curves.csv     that run at the observed frame times, after the time shift
# Settings:
#   CALIBRATE_PARAMS  schema keys (the paper's X4: active.sigma0,active.mu,passive.K,lv.R_p)
#   OBSERVE           observations (LV.V_min,LV.q_max,LV.q_min: the paper's Z)
#   UT_ITERATIONS     at most this many iterations (each 2n+1 runs, side by side with -j)
#   UT_TOL            stop when an iteration's centre run (the last X_new) is within UT_TOL %
#                     of every observation
#   UT_FORM           centred (Gauss-Newton about the centre run) or paper (eqs. 6-8 as printed)
#   UT_ALPHA, UT_NOISE (observation noise, % of each observation), UT_ARGS (more heart-ut update
#   options)
#   COARSE_CELLS      multi-fidelity: the sigma points run on a mesh of this many tetrahedra made
#                     from the same labels; the verification on the patient's mesh
#   SIGMA_THREADS     threads of each coarse sigma-point run (1; empty: the machine's)
CALIBRATE_PARAMS ?= active.sigma0,active.mu,passive.K,lv.R_p
OBSERVE ?= LV.V_min,LV.q_max,LV.q_min
UT_ITERATIONS ?= 3
UT_TOL ?= 0.5
UT_FORM ?= centred
UT_ALPHA ?= 0.1
UT_NOISE ?= 0.1
UT_ARGS ?=
COARSE_CELLS ?=
SIGMA_THREADS ?= 1
CAL := $(P)/calibration
OBSERVED := $(VOLUMES)
MODEL := $(P)/ep/activated.vtu
.PHONY: calibrate verify

calibrate: $(CAL)/params.yaml $(CAL)/errors.csv $(CAL)/curves.csv
verify: $(CAL)/errors.csv

$(CAL) $(CAL)/verify:
	mkdir -p $@

# The sigma points run on the patient's model, or on a coarse model of the same labels.
ifeq ($(COARSE_CELLS),)
SIGMA_MESH := $(MODEL)
SIGMA_SURFACES := $(ED_SURFACES)
CENTRE_RUN = $(1)/runs/000
else
# Multi-fidelity: each iteration's centre also runs on the patient's mesh (utK/fine/): the
# update takes its innovation from it, the convergence check looks at it.
CENTRE_RUN = $(1)/fine
FINE_CENTRE = --fine-centre $(CAL)/ut$(1)/fine $(if $(filter-out 1,$(1)),--previous $(CAL)/ut$(shell expr $(1) - 1))
$(CAL)/ut%/fine/params.yaml: $(CAL)/ut%/design.csv
	mkdir -p $(@D) && cp $(CAL)/ut$*/runs/000/params.yaml $@
$(CAL)/ut%/fine/status: $(CAL)/ut%/fine/params.yaml $(MODEL) $(ED_SURFACES) $(call unloaded_of,$(MODEL))
	$(call run_folder,$(CAL)/ut$*/fine,$(MODEL),$(ED_SURFACES))
COARSE := $(CAL)/coarse
SIGMA_MESH := $(COARSE)/activated.vtu
SIGMA_SURFACES := $(COARSE)/surfaces.vtp
$(COARSE):
	mkdir -p $@
$(COARSE)/mesh.vtu $(COARSE)/surfaces.vtp $(COARSE)/rings.vtp $(COARSE)/quality.csv &: $(LABEL_IMAGE) | $(COARSE)
	$(call heart_mesh,$<,$(COARSE),$(COARSE_CELLS))
$(COARSE)/fibred.vtu: $(COARSE)/mesh.vtu $(COARSE)/surfaces.vtp
	$(call heart_fibres,$<,$(COARSE)/surfaces.vtp,$@)
$(COARSE)/activated.vtu $(COARSE)/activation.csv &: $(COARSE)/fibred.vtu $(ONSETS)
	$(call heart_activate,$<,$(COARSE)/surfaces.vtp,$(COARSE)/activated.vtu,$(COARSE)/activation.csv)
$(COARSE)/unloaded.vtu $(COARSE)/unload.csv &: $(COARSE)/activated.vtu $(COARSE)/surfaces.vtp $(PARAMS)
	$(call heart_unload,$<,$(COARSE)/surfaces.vtp,$(PARAMS))
endif

# The run folders a study's design.csv lists (read when make starts: the loop below makes
# design.csv in one make and the runs in the next).
run_folders = $(addprefix $(1)/runs/,$(shell awk -F, 'NR > 1 {printf "%03d ", $$1}' $(1)/design.csv 2>/dev/null))

$(CAL)/ut1/design.csv: $(PARAMS) $(OBSERVED) | $(CAL)
	$(BIN)/heart-ut sigma $(if $(PARAMS),--params $(PARAMS)) --calibrate $(CALIBRATE_PARAMS) \
	  --observed $(OBSERVED) --alpha $(UT_ALPHA) -o $(CAL)/ut1

# Iteration K > 1 starts from iteration K-1's X_new, with the spread its step left.
define ut_iteration
$(CAL)/ut$(1)/design.csv: $(CAL)/ut$(2)/update.yaml
	$$(BIN)/heart-ut sigma --previous $(CAL)/ut$(2) -o $(CAL)/ut$(1)
endef
$(foreach k,$(shell seq 2 $(UT_ITERATIONS)),$(eval $(call ut_iteration,$(k),$(shell expr $(k) - 1))))

# runs/NNN/params.yaml come with design.csv.
$(CAL)/ut%/status: $(CAL)/ut%/params.yaml $(SIGMA_MESH) $(SIGMA_SURFACES) $(call unloaded_of,$(SIGMA_MESH))
	$(call run_folder,$(CAL)/ut$*,$(SIGMA_MESH),$(SIGMA_SURFACES),,$(if $(COARSE_CELLS),$(if $(SIGMA_THREADS),HEART_THREADS=$(SIGMA_THREADS))))

.SECONDEXPANSION:
$(CAL)/ut%/update.yaml: $(CAL)/ut%/design.csv $(OBSERVED) $$(addsuffix /status,$$(call run_folders,$(CAL)/ut$$*) $(if $(COARSE_CELLS),$(CAL)/ut$$*/fine))
	$(BIN)/heart-ut update $(CAL)/ut$* --observed $(OBSERVED) --observe $(OBSERVE) \
	  --form $(UT_FORM) --noise $(UT_NOISE) --tol $(UT_TOL) $(call FINE_CENTRE,$*) $(UT_ARGS)

# The iterations, one make each (design, then its runs side by side). From the second on, the
# centre run (the last X_new) goes first: when it matches to UT_TOL the calibration stops there
# without the other 2n runs. Otherwise the update, until UT_ITERATIONS are done. Multi-fidelity
# runs the fine centre alone first in the first iteration too (with all the cores its threads
# can use), then the coarse sigma points side by side, one thread each (SIGMA_THREADS): a 10k
# beat is no faster on two threads (11.7 s on one and on two here), and two runs of two
# threads on two cores, or a fine run beside coarse ones, slow each other down (docs/calibration.md).
UT_CHECK = $(BIN)/heart-ut check $(1) --observed $(OBSERVED) --observe $(OBSERVE) --tol $(UT_TOL) -q
SUBMAKE = $(MAKE) --no-print-directory -f $(firstword $(MAKEFILE_LIST)) P=$(P)
# '+': the sub-makes reach $(MAKE) through SUBMAKE, which make does not see as recursive; without
# it they lose the jobserver and run their runs one at a time.
$(CAL)/calibrated.yaml: $(PARAMS) $(OBSERVED) $(SIGMA_MESH) $(SIGMA_SURFACES) $(call unloaded_of,$(SIGMA_MESH)) $(call unloaded_of,$(MODEL)) | $(CAL)
	+@k=1; while :; do \
	  d=$(CAL)/ut$$k; $(SUBMAKE) $$d/design.csv || exit 1; \
	  if [ $$k -gt 1 ] || [ -n "$(COARSE_CELLS)" ]; then $(SUBMAKE) $(call CENTRE_RUN,$$d)/status || exit 1; fi; \
	  if [ $$k -gt 1 ]; then \
	    if [ "$$($(call UT_CHECK,$(call CENTRE_RUN,$$d)))" = converged ]; then final=$$d/base.yaml; break; fi; fi; \
	  $(SUBMAKE) $$d/update.yaml || exit 1; final=$$d/params_new.yaml; \
	  if grep -q '^converged: true' $$d/update.yaml || [ $$k -ge $(UT_ITERATIONS) ]; then break; fi; \
	  k=$$((k + 1)); done; \
	  cp $$final $@.tmp && mv $@.tmp $@ && echo "calibrated: $$final"

$(CAL)/params.yaml: $(CAL)/calibrated.yaml
	cp $< $@.tmp && mv $@.tmp $@

$(CAL)/verify/params.yaml: $(CAL)/calibrated.yaml | $(CAL)/verify
	cp $< $@.tmp && mv $@.tmp $@

$(CAL)/verify/status: $(CAL)/verify/params.yaml $(MODEL) $(ED_SURFACES) $(call unloaded_of,$(MODEL))
	$(call run_folder,$(CAL)/verify,$(MODEL),$(ED_SURFACES),--end-systole $(CAL)/verify/end_systole.vtu)

$(CAL)/errors.csv $(CAL)/curves.csv &: $(CAL)/verify/status $(OBSERVED)
	$(BIN)/heart-ut errors $(CAL)/verify --observed $(OBSERVED) --observe $(OBSERVE) \
	  -o $(CAL)/errors.csv --aligned $(CAL)/curves.csv
