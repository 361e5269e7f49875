# Step 1-2 and the validation runs: DNS of the base flow and of every forced input.
# Each DNS rule writes progress (step, time, rate, ETA) to its log and its cost to a benchmark
# file; checkpoints live outside the outputs, so `--rerun-incomplete` resumes a killed run.


rule baseflow:
    output:
        f"{DNS}/baseflow.nc",
    log:
        f"{LOGS}/dns/M{{mach}}/baseflow.log",
    benchmark:
        f"{BENCH}/dns/M{{mach}}/baseflow.tsv"
    conda:
        "../../envs/flexwing.yaml"
    threads: DNS_RESOURCES["baseflow_threads"]
    resources:
        mem_mb=DNS_RESOURCES["dns_mem_mb"],
        runtime=DNS_RESOURCES["dns_runtime_min"],
    params:
        case=dns_case("baseflow"),
        checkpoint=f"{CKPT}/M{{mach}}/baseflow.npz",
    script:
        "../scripts/dns_baseflow.py"


rule pulse:
    input:
        baseflow=f"{DNS}/baseflow.nc",
    output:
        f"{DNS}/pulse/{{input}}.nc",
    log:
        f"{LOGS}/dns/M{{mach}}/pulse/{{input}}.log",
    benchmark:
        f"{BENCH}/dns/M{{mach}}/pulse/{{input}}.tsv"
    conda:
        "../../envs/flexwing.yaml"
    threads: DNS_RESOURCES["dns_threads"]
    resources:
        mem_mb=DNS_RESOURCES["dns_mem_mb"],
        runtime=DNS_RESOURCES["dns_runtime_min"],
    params:
        case=dns_case("pulse"),
        checkpoint=f"{CKPT}/M{{mach}}/pulse/{{input}}.npz",
    script:
        "../scripts/dns_forced.py"


rule sine:
    input:
        baseflow=f"{DNS}/baseflow.nc",
    output:
        f"{DNS}/sine/{{input}}_w{{omega}}.nc",
    log:
        f"{LOGS}/dns/M{{mach}}/sine/{{input}}_w{{omega}}.log",
    benchmark:
        f"{BENCH}/dns/M{{mach}}/sine/{{input}}_w{{omega}}.tsv"
    conda:
        "../../envs/flexwing.yaml"
    threads: DNS_RESOURCES["dns_threads"]
    resources:
        mem_mb=DNS_RESOURCES["dns_mem_mb"],
        runtime=DNS_RESOURCES["dns_runtime_min"],
    params:
        case=dns_case("sine"),
        checkpoint=f"{CKPT}/M{{mach}}/sine/{{input}}_w{{omega}}.npz",
    script:
        "../scripts/dns_forced.py"


rule maneuver:
    input:
        baseflow=f"{DNS}/baseflow.nc",
    output:
        f"{DNS}/maneuver/{{name}}.nc",
    log:
        f"{LOGS}/dns/M{{mach}}/maneuver/{{name}}.log",
    benchmark:
        f"{BENCH}/dns/M{{mach}}/maneuver/{{name}}.tsv"
    conda:
        "../../envs/flexwing.yaml"
    threads: DNS_RESOURCES["dns_threads"]
    resources:
        mem_mb=DNS_RESOURCES["dns_mem_mb"],
        runtime=DNS_RESOURCES["dns_runtime_min"],
    params:
        case=dns_case("maneuver"),
        checkpoint=f"{CKPT}/M{{mach}}/maneuver/{{name}}.npz",
    script:
        "../scripts/dns_forced.py"


# Grid convergence (target `grid_convergence`, not in `all`): one input's pulse on several grids.


rule grid_baseflow:
    output:
        "results/grid_convergence/{grid}/baseflow.nc",
    log:
        f"{LOGS}/grid_convergence/{{grid}}/baseflow.log",
    benchmark:
        f"{BENCH}/grid_convergence/{{grid}}/baseflow.tsv"
    conda:
        "../../envs/flexwing.yaml"
    threads: DNS_RESOURCES["baseflow_threads"]
    resources:
        mem_mb=DNS_RESOURCES["dns_mem_mb"],
        runtime=DNS_RESOURCES["dns_runtime_min"],
    params:
        case=dns_case("grid_baseflow"),
        checkpoint=f"{CKPT}/grid_convergence/{{grid}}/baseflow.npz",
    script:
        "../scripts/dns_baseflow.py"


rule grid_pulse:
    input:
        baseflow="results/grid_convergence/{grid}/baseflow.nc",
    output:
        "results/grid_convergence/{grid}/pulse.nc",
    log:
        f"{LOGS}/grid_convergence/{{grid}}/pulse.log",
    benchmark:
        f"{BENCH}/grid_convergence/{{grid}}/pulse.tsv"
    conda:
        "../../envs/flexwing.yaml"
    threads: DNS_RESOURCES["dns_threads"]
    resources:
        mem_mb=DNS_RESOURCES["dns_mem_mb"],
        runtime=DNS_RESOURCES["dns_runtime_min"],
    params:
        case=dns_case("grid_pulse"),
        checkpoint=f"{CKPT}/grid_convergence/{{grid}}/pulse.npz",
    script:
        "../scripts/dns_forced.py"


# Steady lift (target `steady_lift`, not in `all`; check 6): the plate held at one input.


rule steady_run:
    input:
        unpack(steady_initial),
    output:
        campaign.STEADY_RUN,
    log:
        f"{LOGS}/steady_lift/{{grid}}/{{input}}.log",
    benchmark:
        f"{BENCH}/steady_lift/{{grid}}/{{input}}.tsv"
    conda:
        "../../envs/flexwing.yaml"
    threads: DNS_RESOURCES["dns_threads"]
    resources:
        mem_mb=DNS_RESOURCES["dns_mem_mb"],
        runtime=DNS_RESOURCES["dns_runtime_min"],
    params:
        case=dns_case("steady"),
        checkpoint=f"{CKPT}/steady_lift/{{grid}}/{{input}}.npz",
    script:
        "../scripts/dns_steady.py"
