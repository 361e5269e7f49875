# Step 6: what each model means for feedback control (poles, RHP zeros, delay, gains).


rule control_facts:
    input:
        model=f"{ROM}/{{input}}.nc",
    output:
        "results/control/M{mach}/{input}.yaml",
    log:
        f"{LOGS}/control/M{{mach}}/{{input}}.log",
    conda:
        "../../envs/flexwing.yaml"
    script:
        "../scripts/control_facts.py"


# Issue 21, part 1 (target `control`, not in `all`): each model reduced by balanced truncation
# to the smallest order within the validation targets, with the order-vs-error table.


rule model_reduction:
    input:
        model=f"{ROM}/{{input}}.nc",
        pulse=f"{DNS}/pulse/{{input}}.nc",
        bode=f"{VAL}/bode_{{input}}.nc",
    output:
        table=f"results/control/M{{mach}}/{{input}}_reduction.csv",
        model=f"results/control/M{{mach}}/{{input}}_reduced.nc",
    log:
        f"{LOGS}/control/M{{mach}}/{{input}}_reduction.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        thresholds=config["validation"],
    script:
        "../scripts/model_reduction.py"


rule control:
    input:
        expand(
            "results/control/M{mach}/{input}_reduction.csv",
            mach=MACHS,
            input=[k for k in INPUTS if labels.mode_number(k)],
        ),
