# Stage 1: the labelled image to the tagged mesh.
#   $(P)/labels.mha (or labels.nii.gz)
#   -> $(P)/mesh/mesh.vtu, surfaces.vtp, rings.vtp, quality.csv
# Settings: MESH_CELLS (target tetrahedra), MESH_ARGS (more heart-mesh options, e.g. --labels).
MESH_CELLS ?= 80000
MESH_ARGS ?=
LABELS := $(firstword $(wildcard $(P)/labels.mha $(P)/labels.nii.gz) $(P)/labels.mha)
.PHONY: mesh
mesh: $(P)/mesh/mesh.vtu

$(P)/mesh:
	mkdir -p $@

# One recipe makes all four files (a grouped target).
$(P)/mesh/mesh.vtu $(P)/mesh/surfaces.vtp $(P)/mesh/rings.vtp $(P)/mesh/quality.csv &: $(LABELS) | $(P)/mesh
	$(BIN)/heart-mesh $< --target-cells $(MESH_CELLS) $(MESH_ARGS) -o $(P)/mesh/mesh.vtu \
	  --surfaces $(P)/mesh/surfaces.vtp --rings $(P)/mesh/rings.vtp --quality $(P)/mesh/quality.csv
