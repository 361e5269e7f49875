# Steps 3-4: ERA on each pulse response (model of eq. 5 per input), then superposition.


rule identify:
    input:
        unpack(pulse_runs),
    output:
        f"{ROM}/{{input}}.nc",
    log:
        f"{LOGS}/rom/M{{point}}/{{input}}.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        sysid=sysid_options,
    script:
        "../scripts/identify.py"


rule rom:
    input:
        models=input_models,
    output:
        f"{ROM}/combined.nc",
    log:
        f"{LOGS}/rom/M{{point}}/combined.log",
    conda:
        "../../envs/flexwing.yaml"
    script:
        "../scripts/rom.py"
