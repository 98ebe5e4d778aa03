# Stage 1: the labelled image to the tagged mesh.
#   $(P)/labels.mha (or labels.nii.gz)
#   -> $(P)/mesh/mesh.vtu, surfaces.vtp, rings.vtp, quality.csv
# Settings: MESH_CELLS (target tetrahedra), LABELS (the image's label values, as heart-mesh
# --labels takes them: myo=2,lv=3,rv=1; default myo=1,lv=2,rv=3), MESH_ARGS (more heart-mesh
# options, e.g. --rv-wall 3).
MESH_CELLS ?= 80000
LABELS ?=
MESH_ARGS ?=
LABEL_IMAGE := $(firstword $(wildcard $(P)/labels.mha $(P)/labels.nii.gz) $(P)/labels.mha)
# $(call heart_mesh,IMAGE,FOLDER,CELLS): mesh.vtu, surfaces.vtp, rings.vtp, quality.csv in FOLDER
heart_mesh = $(BIN)/heart-mesh $(1) --target-cells $(3) $(if $(LABELS),--labels $(LABELS)) \
  $(MESH_ARGS) -o $(2)/mesh.vtu \
  --surfaces $(2)/surfaces.vtp --rings $(2)/rings.vtp --quality $(2)/quality.csv
.PHONY: mesh
mesh: $(P)/mesh/mesh.vtu

$(P)/mesh:
	mkdir -p $@

# One recipe makes all four files (a grouped target). A patient without a label map who put
# mesh.vtu and surfaces.vtp in $(P)/mesh/ uses them as they are.
ifneq ($(wildcard $(LABEL_IMAGE))$(if $(wildcard $(P)/mesh/mesh.vtu),,none),)
$(P)/mesh/mesh.vtu $(P)/mesh/surfaces.vtp $(P)/mesh/rings.vtp $(P)/mesh/quality.csv &: $(LABEL_IMAGE) | $(P)/mesh
	$(call heart_mesh,$<,$(P)/mesh,$(MESH_CELLS))
endif
# Neither a label map nor a mesh: say what the first stage expects (the bundled synthetic
# patients make their own).
ifeq ($(wildcard $(LABEL_IMAGE) $(P)/mesh/mesh.vtu)$(filter $(P),$(SYNTHETIC_PATIENTS)),)
$(LABEL_IMAGE):
	@echo "$@: missing: the patient's end-diastolic label map (labels.mha or labels.nii.gz;" \
	  "0 background, 1 myocardium, 2 LV pool, 3 RV pool, or other values with LABELS=...)," \
	  "or its own mesh/mesh.vtu and mesh/surfaces.vtp" >&2; exit 2
endif
