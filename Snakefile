# obstacle_phase: raw recordings -> joint angles -> segments -> GA search -> training -> real-time
# simulations -> every figure and table of the paper. Rules live in workflow/rules/, logic in
# src/obstacle_phase/. Override any config value with
#   snakemake -c2 all --config 'overrides=["noise.sigma_deg_step=0.05"]'


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/awinda_common.smk"
include: "workflow/rules/data.smk"
include: "workflow/rules/model.smk"
include: "workflow/rules/experiments.smk"
include: "workflow/rules/realism.smk"
include: "workflow/rules/real.smk"
include: "workflow/rules/kiel.smk"
include: "workflow/rules/awinda.smk"
include: "workflow/rules/datasets.smk"


rule all:
    default_target: True
    input:
        ALL_TARGETS,
