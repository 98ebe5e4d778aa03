# Stage 1: the labelled image to the tagged mesh.
#   $(P)/labels.mha (or labels.nii.gz)
#   -> $(P)/mesh/mesh.vtu, surfaces.vtp, rings.vtp, quality.csv
# Settings: MESH_CELLS (target tetrahedra), MESH_ARGS (more heart-mesh options, e.g. --labels).
MESH_CELLS ?= 80000
MESH_ARGS ?=
LABELS := $(firstword $(wildcard $(P)/labels.mha $(P)/labels.nii.gz) $(P)/labels.mha)
# $(call heart_mesh,LABELS,FOLDER,CELLS): mesh.vtu, surfaces.vtp, rings.vtp, quality.csv in FOLDER
heart_mesh = $(BIN)/heart-mesh $(1) --target-cells $(3) $(MESH_ARGS) -o $(2)/mesh.vtu \
  --surfaces $(2)/surfaces.vtp --rings $(2)/rings.vtp --quality $(2)/quality.csv
.PHONY: mesh
mesh: $(P)/mesh/mesh.vtu

$(P)/mesh:
	mkdir -p $@

# One recipe makes all four files (a grouped target). A patient without a label map who put
# mesh.vtu and surfaces.vtp in $(P)/mesh/ uses them as they are.
ifneq ($(wildcard $(LABELS))$(if $(wildcard $(P)/mesh/mesh.vtu),,none),)
$(P)/mesh/mesh.vtu $(P)/mesh/surfaces.vtp $(P)/mesh/rings.vtp $(P)/mesh/quality.csv &: $(LABELS) | $(P)/mesh
	$(call heart_mesh,$<,$(P)/mesh,$(MESH_CELLS))
endif
