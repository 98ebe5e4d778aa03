# The bundled demonstration: synthetic patients whose truth is known, calibrated end to end.
#   make -f Makefile.pipeline demo      patients/demo: the phantom's labels, a volume curve
#                                        from a beat with parameters 20-30% off the defaults,
#                                        calibrated from the defaults to the report
#   make -f Makefile.pipeline cohort    every patient of PATIENTS (default: patients/demo and
#                                        patients/demo2, a smaller, rotated heart with other
#                                        true parameters) to its report, then cohort/
# A demo patient is small (DEMO_CELLS tetrahedra, 5,000 by default: coarse, so that it runs in
# minutes on two cores) and unloaded (UNLOAD = yes): its data's EDV is its image's, as a real
# patient's is. Its settings are in its patient.mk, its truth in truth.yaml.
DEMO_CELLS ?= 5000
PATIENTS ?= patients/demo patients/demo2
COHORT ?= cohort
.PHONY: demo demo-inputs cohort

# $(call demo_inputs,FOLDER,PHANTOM_ARGS,TRUTH_YAML): the labels, patient.mk, truth.yaml.
define demo_inputs
$(1)/labels.mha:
	$$(BIN)/heart-phantom -q -o $$@ $(2)
$(1)/patient.mk:
	@mkdir -p $(1) && printf 'MESH_CELLS = $$(DEMO_CELLS)\nVOLUME_INPUT = table\nUNLOAD = yes\nUT_ITERATIONS = 2\nUT_TOL = 0.5\n' > $$@
$(1)/truth.yaml:
	@mkdir -p $(1) && printf '$(3)' > $$@
endef
$(eval $(call demo_inputs,patients/demo,,active:\n  sigma0: 8.5 MPa\n  mu: 0.38 MPa.s\npassive:\n  K: 10 MPa\nlv:\n  R_p: 90 MPa.m^-3.s\n))
$(eval $(call demo_inputs,patients/demo2,--scale 0.9 --rotate 15,active:\n  sigma0: 5.6 MPa\n  mu: 0.6 MPa.s\npassive:\n  K: 16 MPa\nlv:\n  R_p: 60 MPa.m^-3.s\n))

# The data: the truth's beat on the patient's own model (unloaded at the truth), sampled at
# 30 frames as an image would be. Made for a patient folder P with a truth.yaml.
ifneq ($(wildcard $(P)/truth.yaml),)
$(P)/volumes.csv: $(P)/truth.yaml $(P)/ep/activated.vtu $(ED_SURFACES)
	$(BIN)/heart-simulate -q --mesh $(P)/ep/activated.vtu --surfaces $(ED_SURFACES) \
	  --params $(P)/truth.yaml --unload -o $(P)/truth_curves.csv
	$(BIN)/heart-observe -q $(P)/truth_curves.csv --period $(PERIOD) --resample-frames 30 \
	  --frames-out $@ -o $(P)/truth_observations.csv
endif

demo-inputs: patients/demo/labels.mha patients/demo/patient.mk patients/demo/truth.yaml
demo: demo-inputs
	+@$(MAKE) --no-print-directory -f $(firstword $(MAKEFILE_LIST)) P=patients/demo all

# Each patient in turn (its runs side by side with -j), its wall time kept, then the cohort.
cohort: $(foreach p,$(filter patients/demo patients/demo2,$(PATIENTS)),$(p)/labels.mha $(p)/patient.mk $(p)/truth.yaml)
	+@mkdir -p $(COHORT) && echo patient,seconds > $(COHORT)/times.csv.tmp && \
	  for p in $(PATIENTS); do start=$$(date +%s.%N); \
	    $(MAKE) --no-print-directory -f $(firstword $(MAKEFILE_LIST)) P=$$p all || exit 1; \
	    awk -v p=$$p -v a=$$start -v b=$$(date +%s.%N) 'BEGIN {printf "%s,%.1f\n", p, b - a}' \
	      >> $(COHORT)/times.csv.tmp; done && \
	  mv $(COHORT)/times.csv.tmp $(COHORT)/times.csv && \
	  $(BIN)/heart-report --cohort $(PATIENTS) --times $(COHORT)/times.csv -o $(COHORT) && \
	  echo "cohort: $(COHORT)/cohort.md" && cat $(COHORT)/cohort.md | sed -n '/^|/p'
