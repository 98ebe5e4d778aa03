# Stage 5: the forward beat.
#   $(P)/ep/activated.vtu, $(P)/mesh/surfaces.vtp (+ $(P)/params.yaml, optional: every
#   parameter not in it takes its default; heart-simulate --print-defaults lists them)
#   -> $(P)/sim/curves.csv (volumes, pressures, flows, phases per step), $(P)/sim/beat.csv
#      (EDV, ESV, EF, peak pressures, stroke work, power; solver figures; the unloading's)
# Settings: BEATS (number of beats), SIMULATE_ARGS (more heart-simulate options, e.g.
# --series $(P)/sim/series.pvd --every 4), UNLOAD (below).
#
# UNLOAD = yes: the image's mesh is a heart already filled at its end-diastolic pressures
# (lv.P_at0, rv.P_at0), so each beat starts from the stress-free reference that its own
# parameters' preload brings back to the image (heart-simulate --unload): the simulated EDV is
# the image's, and the preload is a measured input, not a fitting knob. Stage `unload` writes
# the reference at $(P)/params.yaml ($(P)/ep/unloaded.vtu, unload.csv); every run of a sweep
# or a calibration unloads again at its parameters, warm-started from it (a few preload
# solves: the passive parameters of a sigma point change the reference). UNLOAD = no (the
# default, the paper's choice): the mesh itself is stress-free and is inflated by the preload.
BEATS ?= 1
SIMULATE_ARGS ?=
UNLOAD ?= no
PARAMS := $(wildcard $(P)/params.yaml)
# $(call unloaded_of,MESH): the reference next to MESH that its runs start unloading from, or
# nothing without UNLOAD.
unloaded_of = $(if $(filter yes,$(UNLOAD)),$(dir $(1))unloaded.vtu)
# $(call heart_beat,MESH,SURFACES,PARAMS,FOLDER[,MORE]): FOLDER/curves.csv and beat.csv; MORE,
# more heart-simulate options
heart_beat = $(LAUNCHER) $(BIN)/heart-simulate --mesh $(1) --surfaces $(2) \
  $(if $(3),--params $(3)) $(if $(call unloaded_of,$(1)),--unload --unload-start $(call unloaded_of,$(1))) \
  --beats $(BEATS) $(SIMULATE_ARGS) $(5) -o $(4)/curves.csv --summary $(4)/beat.csv
# $(call heart_unload,MESH,SURFACES,PARAMS): the reference of MESH at PARAMS, and its summary
heart_unload = $(LAUNCHER) $(BIN)/heart-unload --mesh $(1) --surfaces $(2) $(if $(3),--params $(3)) \
  -o $(dir $(1))unloaded.vtu --summary $(dir $(1))unload.csv

# $(call run_folder,FOLDER,MESH,SURFACES[,MORE[,ENV]]): one run of a sweep or a calibration,
# from FOLDER/params.yaml (ENV: variable assignments for its command). The run leaves its
# log, its exit code in FOLDER/status, and curves.csv only if it succeeded; a failed run does
# not stop make (the step that reads the runs names it). Delete a run's status to run it again.
define run_folder
	@rm -f $(1)/curves.csv $(1)/beat.csv $(1)/status
	@$(5) $(call heart_beat,$(2),$(3),$(1)/params.yaml,$(1),$(4)) > $(1)/log 2>&1; \
	  code=$$?; echo $$code > $(1)/status.tmp && mv $(1)/status.tmp $(1)/status; \
	  echo "$(1): exit $$code$$(grep -m1 -o 'LV: EDV.*EF [0-9.]*%' $(1)/log | sed 's/^/, /')"
endef
.PHONY: beat unload

beat: $(P)/sim/curves.csv
unload: $(P)/ep/unloaded.vtu

$(P)/ep/unloaded.vtu $(P)/ep/unload.csv &: $(P)/ep/activated.vtu $(ED_SURFACES) $(PARAMS)
	$(call heart_unload,$<,$(ED_SURFACES),$(PARAMS))

$(P)/sim:
	mkdir -p $@

$(P)/sim/curves.csv $(P)/sim/beat.csv &: $(P)/ep/activated.vtu $(ED_SURFACES) $(PARAMS) $(call unloaded_of,$(P)/ep/activated.vtu) | $(P)/sim
	$(call heart_beat,$<,$(ED_SURFACES),$(PARAMS),$(P)/sim)
