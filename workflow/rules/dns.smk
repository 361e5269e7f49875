# Steps 1-2 and the validation runs: DNS of the base flow and of every forced input.
# One rule definition (`baseflow`); the others are `use rule ... with:` variants of it. Each
# DNS job writes progress (step, time, rate, ETA) to its log and its cost to a benchmark file;
# checkpoints live outside the outputs, so `--rerun-incomplete` resumes a killed run. Threads
# and memory can be overridden from a profile (`set-threads`, `set-resources`).


rule baseflow:
    output:
        f"{DNS}/baseflow.nc",
    log:
        f"{LOGS}/dns/M{{point}}/baseflow.log",
    benchmark:
        f"{BENCH}/dns/M{{point}}/baseflow.tsv"
    conda:
        "../../envs/flexwing.yaml"
    threads: DNS_RESOURCES["baseflow_threads"]
    resources:
        mem_mb=DNS_RESOURCES["dns_mem_mb"],
        runtime=DNS_RESOURCES["dns_runtime_min"],
    params:
        runner="baseflow",
        case=dns_case("baseflow"),
        checkpoint=f"{CKPT}/M{{point}}/baseflow.npz",
    script:
        "../scripts/dns.py"


# forced runs, restarted from the base flow of their Mach number. Priorities: the long runs
# first, the short maneuver last; on 2 cores the default campaign's seven one-thread runs then
# pack tighter (18.6 min against 19.8 in the order Snakemake chose, docs/results/README.md)


use rule baseflow as pulse with:
    input:
        baseflow=f"{DNS}/baseflow.nc",
    output:
        f"{DNS}/pulse/{{input}}.nc",
    log:
        f"{LOGS}/dns/M{{point}}/pulse/{{input}}.log",
    benchmark:
        f"{BENCH}/dns/M{{point}}/pulse/{{input}}.tsv"
    priority: 2
    threads: DNS_RESOURCES["dns_threads"]
    params:
        runner="forced",
        case=dns_case("pulse"),
        checkpoint=f"{CKPT}/M{{point}}/pulse/{{input}}.npz",


# the -W_max twin of a pulse (config pulse.paired)
use rule pulse as pulse_minus with:
    output:
        f"{DNS}/pulse/{{input}}_minus.nc",
    log:
        f"{LOGS}/dns/M{{point}}/pulse/{{input}}_minus.log",
    benchmark:
        f"{BENCH}/dns/M{{point}}/pulse/{{input}}_minus.tsv"
    params:
        runner="forced",
        case=dns_case("pulse_minus"),
        checkpoint=f"{CKPT}/M{{point}}/pulse/{{input}}_minus.npz",


use rule pulse as sine with:
    output:
        f"{DNS}/sine/{{input}}_w{{omega}}.nc",
    log:
        f"{LOGS}/dns/M{{point}}/sine/{{input}}_w{{omega}}.log",
    benchmark:
        f"{BENCH}/dns/M{{point}}/sine/{{input}}_w{{omega}}.tsv"
    params:
        runner="forced",
        case=dns_case("sine"),
        checkpoint=f"{CKPT}/M{{point}}/sine/{{input}}_w{{omega}}.npz",


use rule pulse as multisine with:
    output:
        f"{DNS}/multisine/{{input}}.nc",
    log:
        f"{LOGS}/dns/M{{point}}/multisine/{{input}}.log",
    benchmark:
        f"{BENCH}/dns/M{{point}}/multisine/{{input}}.tsv"
    params:
        runner="forced",
        case=dns_case("multisine"),
        checkpoint=f"{CKPT}/M{{point}}/multisine/{{input}}.npz",


use rule pulse as maneuver with:
    output:
        f"{DNS}/maneuver/{{name}}.nc",
    log:
        f"{LOGS}/dns/M{{point}}/maneuver/{{name}}.log",
    benchmark:
        f"{BENCH}/dns/M{{point}}/maneuver/{{name}}.tsv"
    priority: 1
    params:
        runner="forced",
        case=dns_case("maneuver"),
        checkpoint=f"{CKPT}/M{{point}}/maneuver/{{name}}.npz",


# Grid convergence (target `grid_convergence`, not in `all`): one input's pulse on several grids.


use rule baseflow as grid_baseflow with:
    output:
        f"{GRID}/baseflow.nc",
    log:
        f"{LOGS}/grid_convergence/{{grid}}/baseflow.log",
    benchmark:
        f"{BENCH}/grid_convergence/{{grid}}/baseflow.tsv"
    params:
        runner="baseflow",
        case=dns_case("grid_baseflow"),
        checkpoint=f"{CKPT}/grid_convergence/{{grid}}/baseflow.npz",


use rule pulse as grid_pulse with:
    input:
        baseflow=f"{GRID}/baseflow.nc",
    output:
        f"{GRID}/pulse.nc",
    log:
        f"{LOGS}/grid_convergence/{{grid}}/pulse.log",
    benchmark:
        f"{BENCH}/grid_convergence/{{grid}}/pulse.tsv"
    params:
        runner="forced",
        case=dns_case("grid_pulse"),
        checkpoint=f"{CKPT}/grid_convergence/{{grid}}/pulse.npz",


# Steady lift (targets `steady_lift`, `thickness_trend`; check 6): the plate held at one input
# on one grid of a study, from rest or (study key `sequence`) from the coarser grid's flow.


use rule baseflow as steady_run with:
    input:
        unpack(steady_initial),
    output:
        STEADY,
    log:
        f"{LOGS}/steady_lift/{{study}}/{{grid}}/{{input}}.log",
    benchmark:
        f"{BENCH}/steady_lift/{{study}}/{{grid}}/{{input}}.tsv"
    threads: steady_threads
    params:
        runner="steady",
        case=dns_case("steady"),
        checkpoint=f"{CKPT}/steady_lift/{{study}}/{{grid}}/{{input}}.npz",
